"""The rotvis command line."""
