# The two commands a new user needs: `make studio` and `make test`.
# Each target installs what it is missing first, so a fresh clone works.
SHELL := /bin/bash
export CHROMIUM_PATH ?= $(shell command -v chromium || command -v chromium-browser || command -v google-chrome || true)

.PHONY: studio test deps chromium bless typecheck fuzz

# npm writes node_modules/.package-lock.json on every install: a clone whose node_modules is
# already installed (by npm ci or npm install, after the lock file changed) installs nothing.
node_modules/.package-lock.json: package.json package-lock.json
	npm ci --no-audit --no-fund
	touch $@

deps: node_modules/.package-lock.json

chromium:
	@if [ -n "$$CHROMIUM_PATH" ] && [ -x "$$CHROMIUM_PATH" ]; then :; \
	elif command -v chromium >/dev/null 2>&1; then :; \
	elif command -v apt-get >/dev/null 2>&1; then \
	  echo "Chromium not found: installing Debian's chromium with apt-get"; \
	  (apt-get install -y chromium || (apt-get update && apt-get install -y chromium)); \
	else echo "No Chromium found. Install Chromium and set CHROMIUM_PATH=/path/to/chromium." >&2; exit 1; fi

test: deps chromium
	npx tsc -p tsconfig.model.json
	npx tsc -p tsconfig.json --noEmit
	npx vitest run

studio: deps
	npx vite --config vite.config.ts --host 127.0.0.1 --port 5173 --strictPort

bless: deps chromium
	WEFT_BLESS=1 npx vitest run test/three/golden.test.ts test/three/golden-modes.test.ts

typecheck: deps
	npx tsc -p tsconfig.json --noEmit

fuzz: deps
	WEFT_FUZZ_LONG=1 npx vitest run test/fuzz
