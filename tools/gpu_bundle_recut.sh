#!/usr/bin/env bash
# Re-cut parts 1 and 2 of the ../shared/gpu/ bundle into three chunks that fit a device call's 64 MiB carry
# beside this tree's tracked files (each part is ~58 MiB; with the tracked results and policies the call is
# refused as over 64 MiB). Run once after ../shared/gpu/make_bundle.sh .gpu_bundle, then four calls back to back:
#   carry [".gpu_bundle/chunk0"]  command  bash .gpu_bundle/chunk0/stash.sh
#   carry [".gpu_bundle/chunk1"]  command  bash .gpu_bundle/chunk1/stash.sh
#   carry [".gpu_bundle/chunk2"]  command  bash .gpu_bundle/chunk2/stash.sh   (assembles part 1, empties part 2)
#   carry [".gpu_bundle/part3"]   command  bash .gpu_bundle/part3/stash.sh && source /tmp/gpu_env.sh && ...
# To carry this project's compiled kernels too (and the Newton kernels its scenes build), compiled on CPU:
#   python tools/aot_kernel_cache.py --base .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz \
#     --out .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz
set -euo pipefail
b=${1:-.gpu_bundle}
[ -f "$b/part1/site.tar.xz.1" ] && [ -f "$b/part2/site.tar.xz.2" ] || { echo "$b/part1 and $b/part2 needed" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cat "$b/part1/site.tar.xz.1" "$b/part2/site.tar.xz.2" > "$tmp/p12"
split -n 3 -d "$tmp/p12" "$tmp/c"
for k in 0 1 2; do mkdir -p "$b/chunk$k"; mv "$tmp/c0$k" "$b/chunk$k/chunk"; done
sum=$(md5sum < "$tmp/p12" | cut -c1-12)
cat > "$b/chunk0/stash.sh" <<'S'
#!/usr/bin/env bash
set -e
mkdir -p /tmp/gpu_bundle && cp "$(dirname "$0")"/chunk /tmp/gpu_bundle/c0 && echo "chunk 0 of 3 stashed"
S
cat > "$b/chunk1/stash.sh" <<'S'
#!/usr/bin/env bash
set -e
[ -f /tmp/gpu_bundle/c0 ] || { echo "missing chunk 0: the machine went cold"; exit 3; }
cp "$(dirname "$0")"/chunk /tmp/gpu_bundle/c1 && echo "chunk 1 of 3 stashed"
S
cat > "$b/chunk2/stash.sh" <<S
#!/usr/bin/env bash
set -e
for k in 0 1; do [ -f /tmp/gpu_bundle/c\$k ] || { echo "missing chunk \$k: the machine went cold"; exit 3; }; done
cat /tmp/gpu_bundle/c0 /tmp/gpu_bundle/c1 "\$(dirname "\$0")"/chunk > /tmp/gpu_bundle/site.tar.xz.1
: > /tmp/gpu_bundle/site.tar.xz.2
rm /tmp/gpu_bundle/c0 /tmp/gpu_bundle/c1
echo "parts 1+2 assembled: \$(md5sum < /tmp/gpu_bundle/site.tar.xz.1 | cut -c1-12) (expected $sum)"
S
chmod +x "$b"/chunk*/stash.sh
echo "chunks written to $b/chunk0..2 (parts 1+2 md5 $sum)"
