#!/usr/bin/env bash
# Re-cut parts 1 and 2 of the ../shared/gpu/ bundle into chunks that each fit a device call's 64 MiB carry
# beside this tree's tracked files (each part is ~58 MiB; with the tracked results and policies a part is
# refused as over 64 MiB). The chunk count follows the tracked tree's size (CHUNKS overrides it). Run once
# after ../shared/gpu/make_bundle.sh .gpu_bundle, then one call per chunk back to back, then part 3:
#   carry [".gpu_bundle/chunk0"]  command  bash .gpu_bundle/chunk0/stash.sh
#   ...                                    (the last chunk assembles part 1 and empties part 2)
#   carry [".gpu_bundle/part3"]   command  bash .gpu_bundle/part3/stash.sh && source /tmp/gpu_env.sh && ...
# Device calls carry tracked files too: when results grow past a chunk's room, re-run this; when they leave
# no room at all, move them out first (tools/gpu_slim_tree.sh out KEEP...; `back` afterwards).
# To carry this project's compiled kernels too (and the Newton kernels its scenes build), compiled on CPU:
#   python tools/aot_kernel_cache.py --base .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz \
#     --out .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz
set -euo pipefail
b=${1:-.gpu_bundle}
[ -f "$b/part1/site.tar.xz.1" ] && [ -f "$b/part2/site.tar.xz.2" ] || { echo "$b/part1 and $b/part2 needed" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cat "$b/part1/site.tar.xz.1" "$b/part2/site.tar.xz.2" > "$tmp/p12"
limit=$(( 64 * 1024 * 1024 ))
# what travels: the tracked files present in the working tree (du skips, and complains of, deleted ones)
tracked=$(git ls-files -z | { du -cb --files0-from=- 2>/dev/null || true; } | tail -1 | cut -f1)
room=$(( limit - tracked - 2 * 1024 * 1024 ))  # 2 MiB kept for untracked files and the stash scripts
[ "$room" -gt $(( 4 * 1024 * 1024 )) ] || { echo "tracked files ($tracked B) leave no room in a 64 MiB call" >&2; exit 2; }
size=$(stat -c %s "$tmp/p12")
n=${CHUNKS:-$(( (size + room - 1) / room ))}
rm -rf "$b"/chunk*
split -n "$n" -d -a 2 "$tmp/p12" "$tmp/c"
last=$(( n - 1 ))
sum=$(md5sum < "$tmp/p12" | cut -c1-12)
for k in $(seq 0 "$last"); do
  mkdir -p "$b/chunk$k"; mv "$tmp/c$(printf %02d "$k")" "$b/chunk$k/chunk"
  if [ "$k" -lt "$last" ]; then
    cat > "$b/chunk$k/stash.sh" <<S
#!/usr/bin/env bash
set -e
mkdir -p /tmp/gpu_bundle
for j in \$(seq 0 $(( k - 1 ))); do [ -f /tmp/gpu_bundle/c\$j ] || { echo "missing chunk \$j: the machine went cold"; exit 3; }; done
cp "\$(dirname "\$0")"/chunk /tmp/gpu_bundle/c$k && echo "chunk $k of $n stashed"
S
  else
    cat > "$b/chunk$k/stash.sh" <<S
#!/usr/bin/env bash
set -e
for j in \$(seq 0 $(( k - 1 ))); do [ -f /tmp/gpu_bundle/c\$j ] || { echo "missing chunk \$j: the machine went cold"; exit 3; }; done
cat \$(for j in \$(seq 0 $(( k - 1 ))); do echo /tmp/gpu_bundle/c\$j; done) "\$(dirname "\$0")"/chunk > /tmp/gpu_bundle/site.tar.xz.1
: > /tmp/gpu_bundle/site.tar.xz.2
rm /tmp/gpu_bundle/c*
echo "parts 1+2 assembled: \$(md5sum < /tmp/gpu_bundle/site.tar.xz.1 | cut -c1-12) (expected $sum)"
S
  fi
done
chmod +x "$b"/chunk*/stash.sh
echo "$n chunks of $(( $(stat -c %s "$b/chunk0/chunk") / 1024 / 1024 )) MiB written to $b/chunk0..$last (parts 1+2 md5 $sum)"
