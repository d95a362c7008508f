#!/usr/bin/env bash
# Builds the Debian package of this build (cpack -G DEB) and checks what it holds: the
# executables, the default config under /etc (conffiles), the systemd units with their real-time
# settings and watchdog, the control fields; the units pass `systemd-analyze verify` in the
# unpacked tree; the packaged midaas-fcs reads the packaged config.
#   [MIDAAS_EMULATOR=qemu-aarch64] deb_package.sh BUILD_DIR SOURCE_DIR OUT_DIR
set -euo pipefail
build=$1 src=$2 out=$3
read -ra emulator <<<"${MIDAAS_EMULATOR:-}"
# The architecture this build packages for (amd64, or arm64 cross-built).
arch=$(sed -n 's/^set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")
rm -rf "$out"
mkdir -p "$out"
failures=0
fail() {
  echo "FAIL: $1"
  failures=$((failures + 1))
}

(cd "$build" && cpack -G DEB -B "$out" >"$out/cpack.log" 2>&1) || {
  cat "$out/cpack.log"
  echo "FAIL: cpack -G DEB"
  exit 1
}
debs=("$out"/midaas_*.deb)
[ -f "${debs[0]}" ] || { echo "FAIL: cpack wrote no midaas_*.deb in $out"; exit 1; }
deb=${debs[0]}
echo "package: $(basename "$deb")"

# Control fields.
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = midaas ] || fail "Package is '$(field Package)'"
[ -n "$arch" ] && [ "$(field Architecture)" = "$arch" ] ||
  fail "Architecture is '$(field Architecture)', the build is for '$arch'"
version=$(sed -n 's/^project(midaas VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
[ "$(field Version)" = "$version" ] ||
  fail "Version is '$(field Version)', CMakeLists.txt says $version"
depends=$(field Depends)
for lib in libc6 libstdc++6 libmatio11 libddsc0debian iproute2; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib: $depends"
done
echo "Depends: $depends"

# Files.
dpkg-deb -c "$deb" | awk '{print $NF}' | sed 's|^\./|/|' >"$out/files.txt"
for path in /usr/bin/midaas-fcs /usr/bin/midaas-plant /usr/bin/midaas /etc/midaas/fcs.json \
  /etc/midaas/cyclonedds.xml /etc/default/midaas /lib/systemd/system/midaas-fcs.service \
  /lib/systemd/system/midaas-plant.service /lib/systemd/system/midaas-can.service \
  /usr/lib/midaas/midaas-can-up /usr/share/midaas/scenarios/tracking_task.json \
  /usr/share/doc/midaas/deploy.md; do
  grep -qx "$path" "$out/files.txt" || fail "the package lacks $path"
done
dpkg-deb -c "$deb" | grep -E ' \./usr/bin/midaas-fcs$' | grep -q '^-rwxr-xr-x' ||
  fail "/usr/bin/midaas-fcs is not an executable file"
dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles >"$out/conffiles" 2>/dev/null ||
  fail "no conffiles"
for conf in /etc/midaas/fcs.json /etc/midaas/cyclonedds.xml /etc/default/midaas; do
  grep -qx "$conf" "$out/conffiles" || fail "$conf is not a conffile"
done

# The units' settings.
root="$out/root"
dpkg-deb -x "$deb" "$root"
fcs_unit="$root/lib/systemd/system/midaas-fcs.service"
for setting in Type=notify WatchdogSec= CPUAffinity= LimitRTPRIO= LimitMEMLOCK=infinity \
  "ExecStart=/usr/bin/midaas-fcs --config /etc/midaas/fcs.json"; do
  grep -q "^$setting" "$fcs_unit" || fail "midaas-fcs.service lacks $setting"
done
grep -q '^Restart=on-failure' "$root/lib/systemd/system/midaas-can.service" ||
  fail "midaas-can.service has no restart policy"
grep -q 'restart-ms' "$root/usr/lib/midaas/midaas-can-up" || fail "no bus-off restart-ms"
cmp -s "$root/etc/midaas/fcs.json" "$src/fcs/config/fcs.json" ||
  fail "/etc/midaas/fcs.json differs from fcs/config/fcs.json"

# systemd-analyze verify in the unpacked tree, with the host's own units (targets) and ip beside
# it, as a target with systemd and iproute2 has them. Unknown keys are only warnings: any output
# fails.
if command -v systemd-analyze >/dev/null; then
  cp -rn /lib/systemd/system/. "$root/lib/systemd/system/"
  mkdir -p "$root/sbin"
  cp /sbin/ip "$root/sbin/ip"
  if ! systemd-analyze --root="$root" verify /lib/systemd/system/midaas-fcs.service \
    /lib/systemd/system/midaas-plant.service /lib/systemd/system/midaas-can.service \
    >"$out/verify.log" 2>&1 || [ -s "$out/verify.log" ]; then
    sed 's/^/  | /' "$out/verify.log"
    fail "systemd-analyze verify"
  else
    echo "systemd-analyze verify: the three units pass"
  fi
else
  echo "systemd-analyze not installed: units not verified"
fi

# The packaged flight computer reads the packaged config: it gets as far as its real-time
# set-up (core 1023 does not exist), which comes after the config.
status=0
"${emulator[@]}" "$root/usr/bin/midaas-fcs" --config "$root/etc/midaas/fcs.json" --cpu 1023 \
  >"$out/fcs.log" 2>&1 || status=$?
if [ "$status" -ne 2 ] || ! grep -q "sched_setaffinity(cpu 1023)" "$out/fcs.log"; then
  sed 's/^/  | /' "$out/fcs.log"
  fail "the packaged midaas-fcs with the packaged config (exit $status)"
fi

[ "$failures" -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "all checks passed"
