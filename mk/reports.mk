# mk/reports.mk — the generated reports reproduce and are current (tests/test_reports.sh):
# docs/synth.md's and docs/formal.md's generators on fixed result files
# (tests/reports/), and each committed report's chip revision against the sources.

.PHONY: test-reports
TESTS += test-reports
HELP_LINES += "make test-reports            the report generators on fixed results; committed reports generated from the current chip"
test-reports: | deps-synth
	@tests/test_reports.sh
