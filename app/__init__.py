"""rotvis front ends: the command line (`app.cli`) and, later, the desktop application."""
