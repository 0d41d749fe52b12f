# render/figures/: cairo figures (PNG, SVG, PDF) in the paper's style; sources join ltldmp_render.
