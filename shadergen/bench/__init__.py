"""`shadergen bench`: benchmarks that print tables, write JSON and draw plots.

One module per benchmark (`front-end`, `generate`, `build`, `prune`, `translate`,
`ssao`, `vct`, `lightmap`), each a `Benchmark` (base.py) registered in
`registry.py`.  Benchmarks are programs, not timed tests: every speed figure is a
ratio measured side by side in one run, next to its error where it has one, with
the device and driver strings recorded (device.py).
"""
