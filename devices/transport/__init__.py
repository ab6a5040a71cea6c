"""Transports under the drivers: lines of text over a serial port (pyserial URLs)."""
