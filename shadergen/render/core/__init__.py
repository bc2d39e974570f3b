"""The render core: GL context and programs, inputs bound by reflection, scenes, transforms."""
