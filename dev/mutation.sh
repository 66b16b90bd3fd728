#!/bin/bash
# Mutation testing of one module of pqrep with mutmut (a development tool:
# installed by hand, never in CI; see docs/design.md, "Mutation testing").
#
#   .venv/bin/pip install mutmut==3.8.1
#   dev/mutation.sh judge/readings.py            # -> /tmp/mut/judge_readings/results.txt
#   REF=<commit> dev/mutation.sh judge/readings.py   # the tests of another commit
#   CHILDREN=2 dev/mutation.sh judge/readings.py     # two mutants at a time (default 1)
#
# mutmut reads [tool.mutmut] from pyproject.toml, so each run is made in a
# scratch copy of the committed tree (`git archive`) with the module's section
# appended: its tests, less those that run Snakemake or the whole workflow
# (seconds to minutes a mutant), which faster tests of the same functions
# replace.  None of these tests runs a learner, so no mutant's session compiles
# a kernel (a conftest older than the `kernels` fixture compiled every kernel at
# the start of each session: the copy's is made to skip it).  Prints the score;
# every mutant and its status is in results.txt,
# and `mutmut show NAME` (run in the copy) prints one mutant's change.
set -euo pipefail
module=${1:?usage: dev/mutation.sh MODULE (a path under src/pqrep, e.g. judge/readings.py)}
root=$(cd "$(dirname "$0")/.." && pwd)
mutmut=$root/.venv/bin/mutmut
[ -x "$mutmut" ] || { echo "dev/mutation.sh: $mutmut missing: .venv/bin/pip install mutmut==3.8.1" >&2; exit 2; }

e2e="--deselect=tests/test_claims.py::test_claims_of_the_test_run"
dry="--deselect=tests/test_plan.py::test_an_edit_replans_only_what_runs_the_edited_code
     --deselect=tests/test_plan.py::test_a_learner_edit_replans_its_runs_and_what_reads_them
     --deselect=tests/test_plan.py::test_a_task_edit_replans_everything
     --deselect=tests/test_plan.py::test_a_renamed_output_stops_planning_with_one_line"
search="--deselect=tests/test_readings.py::test_tiny_search_end_to_end
        --deselect=tests/test_readings.py::test_the_spec_reading_is_the_claims_table
        --deselect=tests/test_readings.py::test_a_measure_option_reads_the_metric_the_config_names
        --deselect=tests/test_readings.py::test_the_search_passes_the_audit
        --deselect=tests/test_readings.py::test_a_bad_declaration_stops_with_one_line"
marks="tests/test_figures.py::test_figure_4_marks_the_paper_s_words_at_100_and_1000_episodes_and_the_rules_where_they_read
       tests/test_figures.py::test_figure_5_marks_8_and_40_percent_at_5000_episodes_alone
       tests/test_figures.py::test_figures_without_a_number_of_the_paper_draw_none
       tests/test_figures.py::test_the_paper_s_numbers_are_drawn_only_where_the_runs_reach_their_episodes
       tests/test_figures.py::test_a_rule_s_box_is_at_the_checkpoint_its_claim_is_judged_at"
judge_tasks="tests/test_tasks.py::test_tasks_table_and_claims_by_hand tests/test_tasks.py::test_smoothness_diagnostics_by_hand"

# module -> "extra pytest arguments" and the test files whose tests mutmut may run
case $module in
  judge/paper.py)     extra="--noconftest $e2e"; tests="tests/test_claims.py tests/test_claim_thresholds.py tests/test_statistic.py" ;;
  judge/beyond.py|judge/claims.py|judge/tasks.py)
                      extra="--noconftest $e2e"; tests="tests/test_claims.py tests/test_beyond.py tests/test_judge_tasks.py $judge_tasks" ;;
  judge/readings.py)  extra="--noconftest $search"; tests="tests/test_readings.py tests/test_statistic.py tests/test_claim_readings.py" ;;
  judge/verdicts.py)  extra="--noconftest $e2e"; tests="tests/test_claims.py tests/test_claim_thresholds.py tests/test_verdicts.py" ;;
  judge/targets.py)   extra="--noconftest"; tests="$marks tests/test_targets.py" ;;
  measure/aggregate.py) extra="--noconftest"; tests="tests/test_aggregate.py" ;;
  measure/metrics.py) extra=""; tests="tests/test_metrics.py" ;;
  measure/scale.py)   extra="--noconftest --deselect=tests/test_scale.py::test_memory_of_the_table_learners_is_what_they_allocate
                        --deselect=tests/test_scale.py::test_memory_of_the_model_learners_is_at_most_what_they_allocate
                        --deselect=tests/test_scale.py::test_memory_of_pq_counts_what_it_stored"
                      tests="tests/test_scale.py" ;;
  tasks/ground_truth.py) extra="--deselect=tests/test_ground_truth.py::test_slip_draws_other_actions"; tests="tests/test_ground_truth.py" ;;
  workflow/plan.py)   extra="--noconftest $dry"; tests="tests/test_plan.py tests/test_plan_units.py" ;;
  learners/params.py|workflow/config.py)
                      extra="$e2e $dry $search
                        --deselect=tests/test_toy_learner.py::test_the_toy_kernel_equals_its_twin
                        --deselect=tests/test_toy_learner.py::test_the_toy_learner_runs_through_the_workflow"
                      tests="tests/test_config.py tests/test_params.py tests/test_jobs.py tests/test_claims.py tests/test_plan.py
                        tests/test_readings.py tests/test_toy_learner.py tests/test_reliability.py::test_bad_config_console_script
                        tests/test_tasks.py::test_bad_tasks_stop_with_one_line
                        tests/test_tasks.py::test_a_task_without_grid_coordinates_is_refused
                        tests/test_audit.py::test_missing_manifest_is_one_line" ;;
  *) echo "dev/mutation.sh: no test selection for '$module' (add one to this script)" >&2; exit 2 ;;
esac

name=$(echo "${module%.py}" | tr / _)
dst=/tmp/mut/$name
rm -rf "$dst"; mkdir -p "$dst"
git -C "$root" archive "${REF:-HEAD}" | tar -x -C "$dst"
sed -i 's/^        compile_kernels()$/        pass  # mutation run: no learner runs/' "$dst/tests/conftest.py"
python3 - "$dst/pyproject.toml" "src/pqrep/$module" "$extra" $tests <<'PY'
import json, sys
path, module, extra, *tests = sys.argv[1:]
args = ["-n", "0", "-p", "no:cacheprovider", "-o", "addopts=", "-m", "not slow and not slurm", *extra.split()]
with open(path, "a") as f:
    f.write(f"""
[tool.mutmut]
source_paths = ["src"]
only_mutate = [{json.dumps(module)}]
do_not_mutate = ["src/pqrep/measure/returns.py"]  # numba kernels: a mutant's trampoline does not compile
also_copy = ["config", "workflow", "Snakefile", "profiles"]
pytest_add_cli_args = {json.dumps(args)}
pytest_add_cli_args_test_selection = {json.dumps(tests)}
""")
PY
cd "$dst"
export NUMBA_CACHE_DIR=$dst/.numba_cache
echo "dev/mutation.sh: mutating src/pqrep/$module in $dst (log: $dst/mutmut.log)" >&2
nice -n 10 "$mutmut" run --max-children "${CHILDREN:-1}" > mutmut.log 2>&1 || { echo "dev/mutation.sh: mutmut failed, see $dst/mutmut.log" >&2; exit 1; }
"$mutmut" results --all true > results.txt 2>&1
total=$(grep -cE ': ' results.txt || true)
killed=$(grep -cE ': (killed|timeout)' results.txt || true)
echo "src/pqrep/$module: $killed of $total mutants killed (timeouts counted as killed)"
grep -vE ': (killed|timeout)' results.txt | grep ': ' | sed 's/^ *//' || true
