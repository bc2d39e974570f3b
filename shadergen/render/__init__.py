"""The reference renderers: a render core (GL context, programs, inputs bound by reflection,
scene files, cameras) and one subpackage per renderer.  Importing this package loads
neither numpy nor moderngl; the core and the renderers do.
"""
