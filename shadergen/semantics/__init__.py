"""The typed program: types, symbols, intrinsics, checker, surface rules, material parameters."""
