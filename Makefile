# Entry points: `make demo` (the main job) and `make test`. Everything else is set-up glue.
# The venv and the interface build are made on first use and refreshed when their inputs change.

PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
BUILD ?= build
VENV_STAMP := $(VENV)/.lfd-requirements
MSGS_STAMP := $(VENV)/.lfd-msg-defs
MSG_SOURCES := $(shell find msg_defs -type f) tools/pypi_wheel_include_fix.cmake
PYTEST_ARGS ?=

export AMENT_PREFIX_PATH := $(abspath $(VENV))
export CMAKE_PREFIX_PATH := $(abspath $(VENV))

.PHONY: demo test venv interfaces xmllint clean figure2 bench-core bench colcon-build \
	colcon-test

demo: interfaces
	$(PY) -m lfd_ambiguity.tools.demo

test: interfaces xmllint
	$(PY) -m pytest $(PYTEST_ARGS) test

# Figure 2 of the paper (Section 3 value sets, four spaces, and ours: size as intervals; the 12 demonstrations of
# config/figure2_demonstrations.yaml): docs/figure2.csv and docs/figure2.png. Pure core, no ROS.
figure2: venv
	$(PY) -m lfd_ambiguity.tools.figure2 --csv docs/figure2.csv --png docs/figure2.png \
	  --unrestricted-offset 100 --interval size \
	  --title 'Figure 2 reproduced (Section 3: 144 instances, 12 demonstrations)'

# A benchmark, not a test: prints Algorithm 1 against Definition 8, and |V|=10 against 10^4.
bench-core: venv
	$(PY) benchmarks/bench_core.py

# Not a test: our node against a bare rclpy relay, side by side; prints ours/bare ratios and
# writes artifacts/bench/bench_ros.{json,png}. E.g. make bench BENCH_ARGS='--executor events'
# or BENCH_ARGS='--node-param journal_path:=/tmp/j.sqlite'.
BENCH_ARGS ?=
bench: interfaces
	$(PY) -m benchmarks.bench_ros $(BENCH_ARGS)

# make bench, then the same on the large configuration (50 parameters x 10^4 values, generated
# into artifacts/bench/large_params.yaml), the ratios of both printed side by side.
.PHONY: bench-large
bench-large: interfaces
	$(PY) -m benchmarks.bench_ros --large $(BENCH_ARGS)

# The ROS developer's path: colcon builds and tests both packages (the repository root is an
# ament_python package, msg_defs/ the interfaces; colcon does not descend into a package, so
# both are named) into colcon/ with the venv as the underlay.
COLCON_BASE ?= colcon
COLCON := $(VENV)/bin/colcon --log-base $(COLCON_BASE)/log
COLCON_PATHS := --base-paths . msg_defs
COLCON_DIRS := --build-base $(COLCON_BASE)/build --install-base $(COLCON_BASE)/install
colcon-build: interfaces
	PATH="$(abspath $(VENV))/bin:$$PATH" $(COLCON) build $(COLCON_PATHS) $(COLCON_DIRS) \
	  --event-handlers console_cohesion- summary+ \
	  --cmake-args -DCMAKE_PROJECT_INCLUDE=$(abspath tools/pypi_wheel_include_fix.cmake) \
	  -DPython3_EXECUTABLE=$(abspath $(PY)) -DBUILD_TESTING=OFF
	@echo 'colcon-build: source $(COLCON_BASE)/install/setup.bash to use it (colcon-bash)'

colcon-test: colcon-build xmllint
	PATH="$(abspath $(VENV))/bin:$$PATH" $(COLCON) test $(COLCON_PATHS) $(COLCON_DIRS) \
	  --packages-select lfd_ambiguity --event-handlers console_direct+ \
	  --pytest-args $(PYTEST_ARGS)
	$(COLCON) test-result --test-result-base $(COLCON_BASE)/build --verbose

venv: $(VENV_STAMP)

$(VENV_STAMP): requirements.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	touch $@

# Our messages are an ament_cmake interface package, built by colcon and installed into the
# venv (a ROS prefix since the wheels put lib/ and share/ there). The CMAKE_PROJECT_INCLUDE file
# repairs the wheels' /opt/python include paths inside this build only.
interfaces: $(MSGS_STAMP)

$(MSGS_STAMP): $(VENV_STAMP) $(MSG_SOURCES)
	$(VENV)/bin/colcon --log-base $(BUILD)/log build --base-paths msg_defs \
	  --build-base $(BUILD) --install-base $(VENV) --merge-install \
	  --event-handlers console_cohesion- summary- \
	  --cmake-args -DCMAKE_PROJECT_INCLUDE=$(abspath tools/pypi_wheel_include_fix.cmake) \
	  -DPython3_EXECUTABLE=$(abspath $(PY)) -DLFD_PYTHON_EXECUTABLE=$(abspath $(PY)) \
	  -DBUILD_TESTING=OFF
	$(PY) -c "import lfd_ambiguity_msgs.msg, lfd_ambiguity_msgs.srv"
	touch $@

# What journaling costs per event in the core (prints events/s and ratios; not part of test),
# then the node's start-up at 10^4, 10^5 and 10^6 journaled events, with and without a
# snapshot side by side (benchmarks/bench_journal.py).
.PHONY: bench-journal
bench-journal: interfaces
	$(PY) tools/journal_throughput.py
	$(PY) benchmarks/bench_journal.py

# ament_xmllint calls the xmllint program (Debian: libxml2-utils).
xmllint:
	@command -v xmllint >/dev/null || { \
	  if [ "$$(id -u)" = 0 ]; then \
	    (apt-get update -qq && apt-get install -y -qq libxml2-utils) >/dev/null; \
	  else echo "xmllint missing: install libxml2-utils" >&2; exit 1; fi; }

clean:
	rm -rf $(BUILD) $(VENV) $(COLCON_BASE) artifacts
