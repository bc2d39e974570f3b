"""`shadergen build`: requests, scenes, the content-hash cache, validation, placement, depfiles."""
