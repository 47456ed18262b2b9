#!/usr/bin/env bash
# Device calls carry the whole working tree (64 MiB with the carried paths), and the committed results and
# policies leave too little room for the ../shared/gpu bundle. Before a GPU session, move them out and keep
# only the files the calls need; afterwards move them back:
#
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-16c_h200/checkpoints \
#       results/campaign_2026-12-16b_h100/checkpoints/teacher_model_699.pt
#   bash tools/gpu_bundle_recut.sh        # sizes its chunks to what the slimmed tree leaves room for
#   ... device calls ...
#   bash tools/gpu_slim_tree.sh back
#
# `out` moves results/ and policies/ to $STASH (default /tmp/newton_stairs_stash) and copies each KEEP path
# (file or folder, under results/ or policies/) back into place. `back` puts the stash back and refuses while
# the slimmed tree holds a file the stash lacks (a new result: move it into $STASH/<same path> first, or pass
# FORCE=1 to drop it). Never commit between `out` and `back`: git sees the moved files as deleted.
set -euo pipefail
cd "$(dirname "$0")/.."
stash=${STASH:-/tmp/newton_stairs_stash}
case "${1:-}" in
  out)
    shift
    [ ! -e "$stash" ] || { echo "$stash exists: the tree is already slimmed (run 'back' first)" >&2; exit 2; }
    for keep in "$@"; do
      case "$keep" in results/*|policies/*) ;; *) echo "KEEP paths are under results/ or policies/: $keep" >&2; exit 2 ;; esac
      [ -e "$keep" ] || { echo "no such path: $keep" >&2; exit 2; }
    done
    mkdir -p "$stash" && mv results policies "$stash/"
    mkdir -p results policies
    for keep in "$@"; do mkdir -p "$(dirname "$keep")" && cp -r "$stash/$keep" "$keep"; done
    echo "moved results/ and policies/ to $stash; kept $#; tracked files present now: $(git ls-files -z \
      | { du -cb --files0-from=- 2>/dev/null || true; } | tail -1 | cut -f1) B"
    ;;
  back)
    [ -d "$stash/results" ] && [ -d "$stash/policies" ] || { echo "no stash at $stash" >&2; exit 2; }
    new=$(find results policies -type f | while read -r f; do [ -e "$stash/$f" ] || echo "$f"; done)
    if [ -n "$new" ] && [ "${FORCE:-0}" != 1 ]; then
      echo "these files are not in the stash and would be lost (move them into $stash/<path>, or FORCE=1):" >&2
      echo "$new" >&2; exit 2
    fi
    rm -rf results policies && mv "$stash/results" "$stash/policies" . && rmdir "$stash"
    echo "results/ and policies/ are back"
    ;;
  *) echo "usage: bash tools/gpu_slim_tree.sh out [KEEP ...] | back" >&2; exit 2 ;;
esac
