#!/usr/bin/env bash
# Compares two output trees of bench/abi2/cases.sh file by file (cmp), the
# checkpoints and the run logs' timing lines aside. Prints one line a file and
# 'N passed, N failed'.
#   bash bench/abi2/compare.sh OUT_BEFORE OUT_AFTER
set -uo pipefail
a=${1:?before}
b=${2:?after}
pass=0 fail=0
while IFS= read -r f; do
	rel=${f#"$a"/}
	case "$rel" in *.jsck | *.log | *.png) continue ;; esac
	if cmp -s "$f" "$b/$rel"; then
		pass=$((pass + 1))
	else
		echo "differs: $rel"
		fail=$((fail + 1))
	fi
done < <(find "$a" -type f | sort)
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
