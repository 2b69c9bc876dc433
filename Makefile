# tactile — the two commands users need are `make demo` and `make test` (see README.md).
# Everything runs from a fresh clone with only the Rust toolchain; `make test` installs the
# external peers its tests drive (PrusaSlicer, admesh, rsvg-convert, Chromium, Blender, lib3mf)
# when it runs as root, and says what it skips otherwise.

SHELL := /bin/bash
CARGO ?= cargo
# Real meshes for the corpus test tier (research-only fixtures, never copied into the repo).
SHARED_MESHES ?= $(abspath ../shared/meshes)
TACTILE := target/release/tactile
OUT ?= out

APT_PACKAGES := prusa-slicer admesh librsvg2-bin chromium chromium-driver blender xvfb
PIP_PACKAGES := lib3mf

.PHONY: all build demo test test-deps bench bench-peers lint data profiles clean

all: build

build:
	$(CARGO) build --release --locked

# The main job on a bundled example with the bundled default profile.
demo: build
	@mkdir -p $(OUT)/demo
	$(TACTILE) shapes mug --seed 1 -o $(OUT)/demo/mug.obj
	$(TACTILE) info $(OUT)/demo/mug.obj --units mm

# Installs what the tests drive, when missing. As root it uses apt and pip; otherwise it lists
# what is missing and the tests that need it skip with a message.
test-deps:
	@missing=""; \
	for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "not root: tests that need$$missing will be skipped"; fi; \
	fi
	@for p in $(PIP_PACKAGES); do \
	  python3 -c "import $$p" 2>/dev/null || { \
	    if [ "$$(id -u)" = 0 ] || [ -n "$$VIRTUAL_ENV" ]; then python3 -m pip install -q $$p; \
	    else echo "python package $$p missing: its tests will be skipped"; fi; }; \
	done

test: test-deps
	TACTILE_SHARED_MESHES=$(SHARED_MESHES) $(CARGO) test --release --locked --workspace

bench:
	$(CARGO) bench --locked --workspace

# Peers timed against tactile on the same inputs (PyTorch training, Blender's paper-model add-on).
bench-peers: build
	python3 bench/papercraft_peers.py --tactile $(TACTILE) --meshes $(SHARED_MESHES) --faces 1000,5000 --out bench/results
	$(CARGO) run --release --locked -q -p saliency --example synthetic_rankings -- $(OUT)/peer-train 20 500
	python3 bench/torch_peer.py --tactile $(TACTILE) --data $(OUT)/peer-train --passes 5

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets --locked -- -D warnings

# Regenerates the simulated-crowd training data (deterministic) under data/.
data: build
	@echo "data generation arrives with the shapes issue"

# Trains the default grasp, press and touch profiles from data/ (bit-for-bit reproducible).
profiles: build
	@echo "profile training arrives with the saliency engine"

clean:
	$(CARGO) clean
	rm -rf $(OUT)
