<?xml version="1.0" encoding="UTF-8"?>
<Camera name="View_001">
	<Geometry width="768" height="576" ncx="7.9500000000e+02" nfx="7.5200000000e+02" dx="4.8500000000e-03" dy="4.6500000000e-03" dpx="5.1273271277e-03" dpy="4.6500000000e-03"/>
	<Intrinsic focal="5.5549183034e+00" kappa1="5.1113043639e-03"