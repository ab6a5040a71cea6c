"""Emulated controllers speaking the real protocols, served on pseudo-terminals for tests
and demonstrations.
"""
