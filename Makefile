# The two commands of the README: `make render` and `make test`.
PY := .venv/bin/python
FRAMES ?= 1-4
OUT ?= renders

.PHONY: render test venv bench extension clean
venv:
	@bash scripts/bootstrap.sh

render: venv
	$(PY) scripts/render.py --preset heliocentric --frames $(FRAMES) --resolution 640x360 --out $(OUT)

test: venv
	$(PY) -m pytest -q

bench: venv
	$(PY) scripts/bench.py

extension: venv
	$(PY) scripts/build_extension.py

clean:
	rm -rf dist build_stage renders .pytest_cache
