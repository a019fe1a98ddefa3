# Every target bootstraps .venv (Python 3.13 + pinned packages) first.
PY := .venv/bin/python
PYTEST_ARGS ?=

.PHONY: venv demo test test-core lint test-full references bench bench-quick package clean

venv:
	@bash tools/bootstrap.sh

demo: venv
	$(PY) tools/ovtigre_cli.py demo --out out/demo

test: venv
	$(PY) -m pytest -q tests $(PYTEST_ARGS)

# The fast loop: the core's tests, no bpy.
test-core: venv
	$(PY) -m pytest -q tests/core $(PYTEST_ARGS)

lint: venv
	$(PY) -m ruff check .

test-full: venv
	OVTIGRE_FULL_TESTS=1 $(PY) -m pytest -q tests $(PYTEST_ARGS)

references: venv
	$(PY) tools/make_references.py

bench: venv
	$(PY) -m pip install --quiet -r requirements-bench.txt
	$(PY) bench/bench_core.py
	$(PY) bench/bench_vs_cycles.py
	$(PY) bench/bench_adaptive.py
	$(PY) bench/bench_viewport.py
	$(PY) bench/bench_rays.py --bpy
	$(PY) bench/bench_farm.py

bench-quick: venv
	$(PY) -m pip install --quiet -r requirements-bench.txt
	$(PY) bench/bench_core.py --quick
	$(PY) bench/bench_vs_cycles.py --quick
	$(PY) bench/bench_adaptive.py --quick
	$(PY) bench/bench_viewport.py --quick
	$(PY) bench/bench_rays.py --quick --bpy
	$(PY) bench/bench_farm.py --quick

package: venv
	$(PY) tools/package.py

clean:
	rm -rf out build dist .pytest_cache
