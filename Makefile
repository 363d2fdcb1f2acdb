# Convenience targets; each calls scripts/run, which needs only bash and Python 3.11.
.PHONY: render test bench extension clean
render:
	@scripts/run render
test:
	@scripts/run test
bench:
	@scripts/run bench
extension:
	@scripts/run extension
clean:
	rm -rf dist build_stage renders .pytest_cache
