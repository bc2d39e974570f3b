"""Reports on generated programs: `explain`'s reasons, SPIR-V counts."""
