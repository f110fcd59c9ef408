# The two commands of the README: `make demo` (the simulated robot kicking) and `make test` (every
# test). Both install what is missing (Debian's ROS 1 packages, a venv with pybullet), build the catkin
# workspace out of tree under build/, and take seconds when nothing changed.
SHELL := /bin/bash
ROOT  := $(abspath .)
BUILD := $(ROOT)/build
WS    := $(BUILD)/ws
VENV  := $(BUILD)/venv
PY    := /usr/bin/python3
SUDO  := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
# Debian's ROS tools call whatever python3 is first on PATH: make it the system one.
export PATH := /usr/bin:$(PATH)
# Every ROS command runs with the workspace sourced and the venv's python3 (made from /usr/bin/python3
# with --system-site-packages, it sees Debian's ROS packages and pybullet); catkin builds with it too.
ENV   := source $(WS)/devel/setup.bash && export PATH=$(VENV)/bin:$$PATH

.PHONY: setup build test demo benchmark clean
.DEFAULT_GOAL := demo

setup: $(BUILD)/.debian.stamp $(VENV)/.stamp

$(BUILD)/.debian.stamp: package.xml tools/debian_deps.py
	@mkdir -p $(BUILD)
	@pkgs="$$($(PY) tools/debian_deps.py)" || exit 1; \
	missing=$$(for p in $$pkgs; do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing || exit 1; \
	fi
	@touch $@

$(VENV)/.stamp: tools/requirements.txt $(BUILD)/.debian.stamp
	@[ -x $(VENV)/bin/python3 ] || $(PY) -m venv --system-site-packages $(VENV)
	@$(VENV)/bin/pip install -q --disable-pip-version-check -r tools/requirements.txt
	@touch $@

build: setup
	@# The package in the workspace is a folder of links to the repository's top-level entries (not a
	@# link to the repository itself, which holds build/ and would make a loop for roslaunch's search).
	@[ ! -L $(WS)/src/dynamic_kick ] || rm $(WS)/src/dynamic_kick
	@mkdir -p $(WS)/src/dynamic_kick
	@for f in $(ROOT)/* $(ROOT)/.ci; do [ "$$f" = $(BUILD) ] || ln -sfn $$f $(WS)/src/dynamic_kick/; done
	@for l in $(WS)/src/dynamic_kick/*; do [ -e "$$l" ] || rm -f "$$l"; done
	@# one build at a time: several shells (or helpers) may call make build at once
	@cd $(WS) && flock $(BUILD)/.build.lock catkin_make -DPYTHON_EXECUTABLE=$(VENV)/bin/python3 -DCMAKE_BUILD_TYPE=Release > $(BUILD)/build.log 2>&1 \
	  || { tail -n 60 $(BUILD)/build.log; echo "build failed; full log: $(BUILD)/build.log"; exit 1; }
	@echo "built: $(WS) (log: $(BUILD)/build.log)"

test: build
	@$(ENV) && tools/run_tests

demo: build
	@$(ENV) && python3 scripts/kick_demo

# the kick benchmark on both robots: the kid humanoid's full grid (with 2 ROS goals per direction and
# distance), the teen humanoid's quick grid (1 per direction and distance over ROS)
benchmark: build
	@$(ENV) && python3 scripts/kick_benchmark --ros 2 --json $(BUILD)/benchmark/kick_benchmark.json
	@$(ENV) && python3 scripts/kick_benchmark --urdf urdf/teen_humanoid.urdf --robot-yaml urdf/teen_humanoid.yaml \
	  --quick --ros 1 --plots $(BUILD)/benchmark/teen --json $(BUILD)/benchmark/kick_benchmark_teen.json

clean:
	rm -rf $(BUILD)
