"""The renderer: one motif instanced across the tiles on the GPU (:mod:`.renderer`, moderngl,
offscreen through EGL) and the same picture as SVG (:mod:`.svg`), over shared frame inputs
(:mod:`.inputs`), styles (:mod:`.style`), palettes and colormaps (:mod:`.palettes`), level of detail and culling (:mod:`.lod`), fills
(:mod:`.fill`), GPU buffers (:mod:`.layers`), the tiling-edge arc (:mod:`.edge_arc`) and the GL
context (:mod:`.context`). Imports core and :mod:`tiler.group`."""
