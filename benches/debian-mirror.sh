#!/usr/bin/env sh
# Prints the Debian archive this machine's apt takes its packages from (the first URI of a
# non-security Debian source, deb822 .sources files first, then one-line .list files), so that
# another suite (backports, trixie) comes from the same mirror. Exits 1 when apt has none.
set -eu
for f in /etc/apt/sources.list.d/*.sources; do
    [ -r "$f" ] || continue
    uri=$(awk '/^URIs:/ { for (i = 2; i <= NF; i++) if ($i ~ /debian/ && $i !~ /security/) { print $i; exit } }' "$f")
    if [ -n "$uri" ]; then
        echo "$uri"
        exit 0
    fi
done
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -r "$f" ] || continue
    # deb [options] URI suite components
    uri=$(awk '$1 == "deb" { u = ($2 ~ /^\[/) ? "" : $2; if (u == "") for (i = 3; i <= NF; i++) if ($(i - 1) ~ /\]$/) { u = $i; break }
          if (u ~ /debian/ && u !~ /security/) { print u; exit } }' "$f")
    if [ -n "$uri" ]; then
        echo "$uri"
        exit 0
    fi
done
echo "$0: no Debian source in this machine's apt configuration" >&2
exit 1
