# turboshaft: the two set-up commands are `make demo` and `make test`.
# Each bootstraps .venv when it is missing or older than what it was built from.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.turboshaft-stamp
IFACE  := ros_ws/src/turboshaft_interfaces
IFACE_SOURCES := $(wildcard $(IFACE)/msg/*.msg) $(IFACE)/CMakeLists.txt $(IFACE)/package.xml scripts/build_interfaces.py
PYTEST_ARGS ?=
# pytest-xdist workers: one more than the cores (at most 8): much of the suite is ROS graphs
# waiting, which a spare worker fills. Each worker gets private ROS domains (tests/conftest.py);
# --dist loadgroup keeps a module whose fixture is long to build on one worker, so it is built
# once. Why, and the times measured: docs/development.md ("Tests").
PYTEST_WORKERS ?= $(shell n=$$(nproc 2>/dev/null || echo 1); [ "$$n" -gt 7 ] && n=7; echo $$((n + 1)))
PYTEST_DIST := --dist loadgroup
# Each rclpy process writes a log; keep them out of ~/.ros unless the caller chose a folder.
export ROS_LOG_DIR ?= $(CURDIR)/build/ros_log

.PHONY: all venv test test-fast demo docs bench colcon lock clean distclean

all: venv

venv: $(STAMP)

# Package with its ROS, test and baseline extras, pinned by constraints.txt; then the
# interface package, built with CMake and installed into the venv; then the engine's compiled
# kernels, into the project's cache (~/.cache/turboshaft/numba, keyed by the sources' hash: a
# clone of sources compiled before finds them there; turboshaft.jit).
$(STAMP): pyproject.toml constraints.txt $(IFACE_SOURCES)
	@test -x $(PY) || { echo "creating $(VENV) with $$($(PYTHON) --version)"; $(PYTHON) -m venv $(VENV); }
	$(PY) -m pip install --quiet --disable-pip-version-check -c constraints.txt -e '.[ros,test,baselines,plot,colcon,study,docs]'
	$(PY) scripts/build_interfaces.py
	$(PY) scripts/warm_kernels.py
	@touch $@

test: $(STAMP)
	@mkdir -p "$(ROS_LOG_DIR)"
	$(VENV)/bin/ruff check src tests examples scripts
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict --quiet --site-dir build/site
	$(PY) -m pytest -n $(PYTEST_WORKERS) $(PYTEST_DIST) $(PYTEST_ARGS)

test-fast: $(STAMP)
	@mkdir -p "$(ROS_LOG_DIR)"
	$(VENV)/bin/ruff check src tests examples scripts
	$(PY) -m pytest -n $(PYTEST_WORKERS) $(PYTEST_DIST) -m "not slow" $(PYTEST_ARGS)

# the documentation site into build/site (a broken link or a page not in mkdocs.yml's nav fails);
# `.venv/bin/mkdocs serve` shows it at http://127.0.0.1:8000 while you edit
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict --site-dir build/site
	@echo "the site: build/site/index.html"

demo: $(STAMP)
	@mkdir -p "$(ROS_LOG_DIR)"
	$(VENV)/bin/turboshaft demo

# ros_ws/ built with colcon into build/colcon/install, as on a machine with ROS 2 Jazzy
# (then: source build/colcon/install/setup.bash, or turboshaft launch --install-base build/colcon/install)
colcon: $(STAMP)
	$(PY) scripts/colcon_build.py

bench: $(STAMP)
	$(VENV)/bin/turboshaft bench learning

# Re-resolve the pins from scratch in a throw-away venv (review the diff before committing).
lock:
	rm -rf build/lock-venv && $(PYTHON) -m venv build/lock-venv
	build/lock-venv/bin/pip install --quiet -e '.[ros,test,baselines,plot,colcon,study,docs]'
	{ head -n 2 constraints.txt; build/lock-venv/bin/pip freeze --exclude-editable | grep -v -iE '^(pip|setuptools|wheel)=='; } > constraints.txt.new
	mv constraints.txt.new constraints.txt
	rm -rf build/lock-venv

clean:
	rm -rf build .pytest_cache

distclean: clean
	rm -rf $(VENV)
