"""The control tests run in the built workspace (`make test`); no fixtures of their own."""
