#!/bin/sh
# A newer software adapter beside the system's, for the speed figures of docs/speed.md: Mesa's lavapipe
# from Debian 13's backports (trixie-backports) with the libraries it needs, Debian 13's C
# library among them, unpacked into DIR. Nothing is installed: apt runs on its own sources,
# lists, state and settings under DIR (the system's apt settings are not read), and the
# system's packages stay as they are.
#
#   benches/trixie-lavapipe.sh DIR
#   DIR/run target/release/smelt info       # the adapter line names Mesa 26
#   DIR/run target/release/smelt bench      # any smelt command, on that lavapipe
#
# DIR/run starts PROGRAM (a path, not a name looked up in PATH) with Debian 13's dynamic loader
# and libraries (a program built against an older C library runs on a newer one), and points
# the Vulkan loader at that lavapipe alone. Programs that PROGRAM starts in turn run on the
# system's loader and libraries, which cannot load this lavapipe.
#
# Needs apt-get, dpkg-deb, Debian's archive keyring (package debian-archive-keyring), an amd64
# machine and access to the Debian mirror its apt uses (benches/debian-mirror.sh; about 60 MB
# of packages). Running it again into the same DIR fetches the current packages afresh.
set -eu

if [ $# -ne 1 ]; then
    echo "usage: $0 DIR" >&2
    exit 2
fi
keyring=/usr/share/keyrings/debian-archive-keyring.gpg
for tool in apt-get dpkg dpkg-deb; do
    command -v "$tool" >/dev/null || { echo "$0: $tool not found" >&2; exit 1; }
done
[ -r "$keyring" ] || { echo "$0: $keyring not found (package debian-archive-keyring)" >&2; exit 1; }
arch=$(dpkg --print-architecture)
[ "$arch" = amd64 ] || { echo "$0: this machine is $arch; the packages are amd64" >&2; exit 1; }
mkdir -p -- "$1"
dir=$(CDPATH='' cd -- "$1" && pwd)
case $dir in
    *[\"\$\`\\]*) echo "$0: DIR must not contain \", \$, \` or \\: $dir" >&2; exit 1 ;;
esac

rm -rf "$dir/debs" "$dir/root"
mkdir -p "$dir/apt/lists/partial" "$dir/apt/empty" "$dir/debs" "$dir/root"
# trixie from the Debian mirror this machine's apt already uses
mirror=$("$(dirname -- "$0")/debian-mirror.sh")
cat >"$dir/apt/sources.list" <<EOF
deb [signed-by=$keyring] $mirror trixie main
deb [signed-by=$keyring] $mirror trixie-backports main
EOF
: >"$dir/apt/status"
cat >"$dir/apt/apt.conf" <<EOF
Dir::Etc::main "/dev/null";
Dir::Etc::parts "$dir/apt/empty";
Dir::Etc::preferences "/dev/null";
Dir::Etc::preferencesparts "$dir/apt/empty";
Dir::Etc::sourcelist "$dir/apt/sources.list";
Dir::Etc::sourceparts "$dir/apt/empty";
Dir::State "$dir/apt";
Dir::State::status "$dir/apt/status";
Dir::Cache "$dir/apt";
Dir::Cache::archives "$dir/debs";
APT::Architecture "amd64";
APT::Architectures { "amd64"; };
EOF
export APT_CONFIG="$dir/apt/apt.conf"
apt-get update -qq
# with an empty status file apt fetches the whole dependency closure, the C library included
apt-get install -y -qq --download-only -t trixie-backports mesa-vulkan-drivers libvulkan1
for deb in "$dir"/debs/*.deb; do
    dpkg-deb -x "$deb" "$dir/root"
done

lib="$dir/root/usr/lib/x86_64-linux-gnu"
cat >"$dir/lvp_icd.json" <<EOF
{ "file_format_version": "1.0.1", "ICD": { "library_path": "$lib/libvulkan_lvp.so", "api_version": "1.4.0" } }
EOF
cat >"$dir/run" <<EOF
#!/bin/sh
# Runs PROGRAM [ARGS...] on the lavapipe unpacked by benches/trixie-lavapipe.sh (PROGRAM is a
# path; programs it starts run on the system's libraries).
exec env VK_ICD_FILENAMES="$dir/lvp_icd.json" "$lib/ld-linux-x86-64.so.2" --library-path "$lib" "\$@"
EOF
chmod +x "$dir/run"
version=$(dpkg-deb -f "$(ls "$dir"/debs/mesa-vulkan-drivers_*.deb)" Version)
echo "lavapipe from mesa-vulkan-drivers $version in $dir; run a program on it with $dir/run PROGRAM [ARGS...]"
