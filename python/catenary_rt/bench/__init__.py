"""Step-time benchmarks: the production (Rust) step against a scipy baseline, same model and step."""
