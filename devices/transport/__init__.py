"""Transports under the drivers (`line_transport.LineTransport`): lines of text over a
serial port (`serial_line`, pyserial URLs), or played from a script (`scripted`)."""
