"""Photon-mapped indirect light baked into L1 SH lightmaps (embree, numpy, scipy; GL for
the texels) and drawn at run time.

scene.py makes the bake's world-space triangles from a render scene, uvs.py the
lightmap charts, gpu.py their texels through the generated `lightmap` pass (raster.py
and texels.py on the CPU), photons.py traces and stores photons, gather.py runs the
final gather per texel tile, sh.py holds the L1 SH basis and its reconstructions,
bake.py runs a whole bake through an executor, store.py writes the fp16 textures and
the index, reference.py the brute-force ground truth, runtime.py hands a bake to the
renderers (`--gi lightmap`), image_check.py compares their frames with Mitsuba 3.
"""
