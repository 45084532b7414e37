# actorkit — the two commands: `make run` and `make test`. Both install what they need.
SHELL := /bin/bash
CARGO ?= cargo
BIN := target/release/actorkit
JS := tests/js

.PHONY: run test build lint corpus fuzz bench wasm-check wasm-tools js-deps studio studio-deps chromium blender fmt-check clean

WASM_BINDGEN_VERSION := 0.2.130
WASM := target/wasm32-unknown-unknown/release/actorkit_wasm.wasm
PKG := studio/pkg/actorkit_wasm.js
RUST_SOURCES := $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.lock
STUDIO_SOURCES := $(shell find studio/src -type f) studio/index.html studio/vite.config.ts studio/tsconfig.json
PORT ?= 8080
HOST ?= 127.0.0.1

build:
	$(CARGO) build --release

# The main job on the bundled default actor: rig it and write the rigged glb, then play the
# example reconstruction (two mannequins on path points) to an animated glb and its report.
# Then serve the studio (the movement edit system in the browser) with the mannequin loaded.
run: build studio
	mkdir -p out
	$(BIN) rig examples/mannequin.3ds --out out/mannequin.glb
	$(BIN) scene play examples/reconstruction.json --out out/reconstruction.glb --report out/reconstruction.csv
	$(BIN) studio --dir studio/dist --port $(PORT) --host $(HOST)

test: build fmt-check lint wasm-check js-deps studio chromium blender
	$(CARGO) test --release --workspace
	cd $(JS) && node --test
	cd studio && npx vitest run
	$(BPY) tests/blender/import_glb.py

fmt-check:
	$(CARGO) fmt --all -- --check

# The core's trigonometry is libm's (crates/actorkit/clippy.toml), so native and wasm agree bit for bit.
lint:
	$(CARGO) clippy --release -p actorkit --lib -- -A clippy::all -D clippy::disallowed_methods

# The core must keep building for the browser (the studio's build does it through actorkit-wasm).
wasm-check: $(PKG)

# The browser build: the core through wasm-bindgen into studio/pkg, then the studio (Vite).
wasm-tools:
	@rustup target list --installed | grep -q '^wasm32-unknown-unknown$$' || rustup target add wasm32-unknown-unknown
	@wasm-bindgen --version 2>/dev/null | grep -q ' $(WASM_BINDGEN_VERSION)$$' || \
	  $(CARGO) install --locked wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION) || \
	  { echo "--locked failed (a locked dependency missing from the registry): resolving afresh"; \
	    $(CARGO) install wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION); }

$(PKG): $(RUST_SOURCES) | wasm-tools
	$(CARGO) build --release -p actorkit-wasm --target wasm32-unknown-unknown
	wasm-bindgen --target web --out-dir studio/pkg $(WASM)

studio-deps: studio/node_modules/.package-lock.json

studio/node_modules/.package-lock.json: studio/package-lock.json
	cd studio && npm ci --no-audit --no-fund

studio/dist/index.html: $(PKG) $(STUDIO_SOURCES) studio/node_modules/.package-lock.json
	cd studio && npm run build

studio: studio/dist/index.html

# Browser tests run in Debian's Chromium.
chromium:
	@test -x /usr/bin/chromium || { $$( [ "$$(id -u)" = 0 ] || echo sudo ) apt-get update -q && \
	  $$( [ "$$(id -u)" = 0 ] || echo sudo ) apt-get install -y -q chromium; }

# Blender as a Python module (bpy 4.2, for Python 3.11), to import the glb files we write.
BPY_VERSION := 4.2.0
BPY := target/bpy/bin/python
blender: $(BPY)

$(BPY):
	@python3 -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || \
	  { echo "Blender's bpy $(BPY_VERSION) needs Python 3.11 as python3"; exit 1; }
	rm -rf target/bpy && python3 -m venv target/bpy
	target/bpy/bin/pip install -q --disable-pip-version-check bpy==$(BPY_VERSION)

js-deps: $(JS)/node_modules/.package-lock.json

$(JS)/node_modules/.package-lock.json: $(JS)/package-lock.json
	cd $(JS) && npm ci --no-audit --no-fund

# Fuzzing the readers (3DS, OBJ, glTF, BVH, scenes) with the rig behind them: FUZZ_SECONDS each,
# seeded from ../shared/assets. A finding stops it; make it a regression test (tests/fuzz_findings.rs).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := tds obj gltf bvh scene
fuzz:
	@cargo fuzz --version >/dev/null 2>&1 || $(CARGO) install cargo-fuzz --locked
	@rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
	crates/actorkit/fuzz/seed.sh
	cd crates/actorkit && for t in $(FUZZ_TARGETS); do \
	  cargo +nightly fuzz run $$t fuzz/corpus/$$t -- -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 || exit 1; \
	done

# One row per model of ../shared/assets: rig time, parts, joints, body plan, legs, walk quality.
corpus:
	$(CARGO) run --release -q -p actorkit-cli --example corpus -- ../shared/assets

bench:
	$(CARGO) bench -p actorkit --benches
	$(MAKE) studio
	cd studio && node bench/slider.mjs

clean:
	$(CARGO) clean
	rm -rf out $(JS)/node_modules studio/node_modules studio/pkg studio/dist test-output
