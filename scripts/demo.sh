#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, a build, and `shadowkit demo`.
source "$(dirname "$0")/common.sh"
bash "$SHADOWKIT_ROOT/scripts/install-deps.sh"
configure_and_build "$SHADOWKIT_ROOT/build" -- shadowkit
cd "$SHADOWKIT_ROOT"
exec "$SHADOWKIT_ROOT/build/tools/shadowkit" demo "$@"
