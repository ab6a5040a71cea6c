"""rotvis front ends: the command line (`app.cli`) and the desktop application (`app.gui`).

Importing `app` first checks that rotvis's own `core` and `devices` are the ones imported
(app.package_check): their names are generic, and another project's may shadow them.
"""

from app.package_check import check_packages

check_packages()
