"""The suite runs as the `pj` command does: with the compiled kernels installed into pj_core's seam
(`pj_kernels.install()`; PJ_KERNELS still picks the path, `make test-numpy` runs the numpy reference alone)."""

import pj_kernels

pj_kernels.install()
