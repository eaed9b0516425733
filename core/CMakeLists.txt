# vistask::core, header-only: vistask::Error, the seeded random streams, look_at and the
# small helpers every module shares. Its headers include ViSP core only.
vistask_add_module(core INTERFACE
  PUBLIC visp_core)
