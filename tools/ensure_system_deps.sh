#!/usr/bin/env bash
# open3d imports only when the Debian library libusb-1.0-0 is present. Install it when we are root,
# otherwise print the exact command and stop.
set -euo pipefail
if ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0'; then
  exit 0
fi
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "installing libusb-1.0-0 (needed by open3d)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq libusb-1.0-0 >/dev/null
  exit 0
fi
echo "error: open3d needs the system library libusb-1.0-0; run: sudo apt-get install -y libusb-1.0-0" >&2
exit 1
