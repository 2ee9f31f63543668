# Sourced by budget.sh and draws.sh (after they set $commit): the table's worktree and binary for
# that commit, as run.sh builds them; exits if the binary is not built.
root="$(git rev-parse --show-toplevel)"
table="$root/results/paper-table"
wt="${INK_TABLE_WORKTREE:-$root/../table-$commit}"
bin="$wt/build/app/inkctl/inkctl"
[ -x "$bin" ] || { echo "$(basename "$0" .sh): $bin missing: run results/paper-table/run.sh $commit first" >&2; exit 2; }
