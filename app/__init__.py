"""rotvis front ends: the command line (`app.cli`) and the desktop application (`app.gui`)."""
