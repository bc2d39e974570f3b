"""The bottom floor: source locations, diagnostics, hashing, atomic writes, TOML, data files."""
