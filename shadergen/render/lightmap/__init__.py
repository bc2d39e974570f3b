"""Photon-mapped indirect light baked into L1 SH lightmaps, on the CPU (embree, numpy, scipy).

scene.py makes the bake's world-space triangles from a render scene, uvs.py and
raster.py the lightmap charts and their texels, photons.py traces and stores
photons, gather.py runs the final gather per texel tile, sh.py holds the L1 SH
basis and its reconstructions, bake.py runs a whole bake through an executor,
store.py writes the fp16 textures and the index, reference.py the brute-force
ground truth.
"""
