#!/bin/sh
# rotvis from its bundle, for this user (or with --system, for every user of the machine):
# `rotvis` on the PATH (a link to this folder's), the menu entry and its icon. The folder
# stays where it is: move it first, then run this. --uninstall takes all three away again.
#
#     ./install.sh [--system] [--uninstall]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${XDG_BIN_HOME:-$HOME/.local/bin}
data=${XDG_DATA_HOME:-$HOME/.local/share}
remove=no
for arg in "$@"; do
    case $arg in
        --system) bin=/usr/local/bin; data=/usr/local/share ;;
        --uninstall) remove=yes ;;
        *) echo "usage: $0 [--system] [--uninstall]" >&2; exit 2 ;;
    esac
done
icon=$data/icons/hicolor/256x256/apps/rotvis.png
entry=$data/applications/rotvis.desktop
if [ $remove = yes ]; then
    rm -f "$bin/rotvis" "$icon" "$entry"
    echo "rotvis: removed $bin/rotvis, $entry and $icon"
    exit 0
fi
mkdir -p "$bin" "$(dirname "$icon")" "$(dirname "$entry")"
ln -sf "$here/rotvis" "$bin/rotvis"
cp "$here/_internal/resources/icons/rotvis.png" "$icon"
sed "s|^Exec=rotvis |Exec=\"$here/rotvis\" |" "$here/rotvis.desktop" > "$entry"
command -v update-desktop-database >/dev/null 2>&1 &&
    update-desktop-database -q "$(dirname "$entry")" || true
command -v gtk-update-icon-cache >/dev/null 2>&1 &&
    gtk-update-icon-cache -q -t "$data/icons/hicolor" 2>/dev/null || true
echo "rotvis: $bin/rotvis -> $here/rotvis; the menu entry $entry"
case ":$PATH:" in
    *":$bin:"*) ;;
    *) echo "rotvis: $bin is not on your PATH: add it, or run $here/rotvis" ;;
esac
