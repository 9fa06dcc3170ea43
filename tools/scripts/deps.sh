# Sourced by the scripts: ensure_packages pkg... installs the Debian packages that are missing.
ensure_packages() {
  local missing=()
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "installing Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
# Packages of the host build and the unit tests (clang: run-tests builds the host with clang++;
# libmujoco-dev: the plant's second engine, whose CMake package names libqhull-dev's headers and
# OpenGL's, which it does not pull in itself; libkdl-parser-dev: KDL read from a URDF by its own
# parser, the independent check of --urdf, tests/urdf).
MINORCTL_HOST_PACKAGES=(build-essential clang cmake libeigen3-dev libgtest-dev libgmock-dev libcli11-dev python3 python3-numpy python3-matplotlib tshark can-utils
  liborocos-kdl-dev liburdfdom-dev nlohmann-json3-dev libmujoco-dev libqhull-dev libopengl-dev libgl-dev
  libkdl-parser-dev)
# The scripts use Debian's interpreter, which has the Debian python3-* modules.
MINORCTL_PYTHON=/usr/bin/python3
