#!/usr/bin/env bash
# Installs Mesa 25's lavapipe (a Vulkan driver on the CPU) into a folder of
# its own, without changing the system's drivers: the preview renders and
# its tests run on it on machines without a GPU. Debian 12's own lavapipe
# (22.3) silently drops path samples (../shared/notes/toolchain.md), so
# the packages come from bookworm-backports. Prints the folder. Safe to run
# again.
set -euo pipefail

MESA_VERSION=25.0.7-2~bpo12+1
DRM_VERSION=2.4.123-1~bpo12+1
folder="${MDL_LAVAPIPE_DIR:-$HOME/.cache/mdl-lsp-tools/mesa-$MESA_VERSION}"
icd="$folder/lvp_icd.json"

if [ -f "$icd" ]; then
    echo "$folder"
    exit 0
fi

# The Vulkan loader and the driver's libraries from the system's suite.
need=(libvulkan1 libllvm15 libwayland-client0 libx11-xcb1 libxcb-dri3-0 libxcb-present0
      libxcb-randr0 libxcb-shm0 libxcb-sync1 libxcb-xfixes0 libxshmfence1 libelf1 libexpat1 libzstd1)
missing=()
for package in "${need[@]}"; do
    dpkg -s "$package" >/dev/null 2>&1 || missing+=("$package")
done
if [ "${#missing[@]}" -gt 0 ]; then
    apt-get update -qq >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >&2
fi

# The driver from bookworm-backports, through a private apt state.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lists/partial" "$work/cache/archives/partial"
echo "deb http://deb.debian.org/debian bookworm-backports main" > "$work/sources.list"
apt_options=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
             -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache")
apt-get "${apt_options[@]}" update -qq >&2
(cd "$work" && apt-get "${apt_options[@]}" download -qq \
    "mesa-vulkan-drivers=$MESA_VERSION" "libdrm2=$DRM_VERSION" "libdrm-amdgpu1=$DRM_VERSION" >&2)
mkdir -p "$folder"
for package in "$work"/*.deb; do
    dpkg -x "$package" "$folder"
done
# The manifest names the driver by an absolute path, so that only
# VK_ICD_FILENAMES needs setting.
sed "s|\"library_path\": \"libvulkan_lvp.so\"|\"library_path\": \"$folder/usr/lib/x86_64-linux-gnu/libvulkan_lvp.so\"|" \
    "$folder/usr/share/vulkan/icd.d/lvp_icd.json" > "$icd.partial"
mv "$icd.partial" "$icd"
echo "$folder"
