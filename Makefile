# actorkit — the two commands: `make run` and `make test`. Both install what they need.
SHELL := /bin/bash
CARGO ?= cargo
BIN := target/release/actorkit
JS := tests/js

.PHONY: run test build bench wasm-check js-deps fmt-check clean

build:
	$(CARGO) build --release

# The main job on the bundled default actor: rig it and write the rigged glb, then play the
# example reconstruction (two mannequins on path points) to an animated glb and its report.
run: build
	mkdir -p out
	$(BIN) rig examples/mannequin.3ds --out out/mannequin.glb
	$(BIN) scene play examples/reconstruction.json --out out/reconstruction.glb --report out/reconstruction.csv

test: build fmt-check wasm-check js-deps
	$(CARGO) test --release --workspace
	cd $(JS) && node --test

fmt-check:
	$(CARGO) fmt --all -- --check

# The core must keep building for the browser.
wasm-check:
	@rustup target list --installed | grep -q '^wasm32-unknown-unknown$$' || rustup target add wasm32-unknown-unknown
	$(CARGO) build --release -p actorkit --target wasm32-unknown-unknown

js-deps: $(JS)/node_modules/.package-lock.json

$(JS)/node_modules/.package-lock.json: $(JS)/package-lock.json
	cd $(JS) && npm ci --no-audit --no-fund

bench:
	$(CARGO) bench -p actorkit --benches

clean:
	$(CARGO) clean
	rm -rf out $(JS)/node_modules
