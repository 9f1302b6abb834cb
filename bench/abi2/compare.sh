#!/usr/bin/env bash
# Compares two output trees of bench/abi2/cases.sh file by file (cmp), the
# checkpoints, the run logs and the wall-time columns (cpu, cpue, cpur) of
# statistics files aside. Prints one line a file that differs and
# 'N passed, N failed'.
#   bash bench/abi2/compare.sh OUT_BEFORE OUT_AFTER
set -uo pipefail
a=${1:?before}
b=${2:?after}
pass=0 fail=0
# the file without the columns whose header names a CPU time
strip() {
	awk 'NR == 1 && /cpu/ { for (i = 1; i <= NF; i++) if ($i ~ /^cpu/) drop[i - 1] = 1 }
	     { out = ""; for (i = 1; i <= NF; i++) if (!((i - (NR == 1)) in drop)) out = out " " $i; print out }' "$1"
}
while IFS= read -r f; do
	rel=${f#"$a"/}
	case "$rel" in *.jsck | *.log | *.png) continue ;; esac
	if cmp -s <(strip "$f") <(strip "$b/$rel"); then
		pass=$((pass + 1))
	else
		echo "differs: $rel"
		fail=$((fail + 1))
	fi
done < <(find "$a" -type f | sort)
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
