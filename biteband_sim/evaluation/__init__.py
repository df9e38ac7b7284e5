"""Studies that run many simulated attempts: success tables, stress tests, contact probes."""
