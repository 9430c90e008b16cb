<?xml version="1.0"?>
<Camera name="x"><Geometry width="768" height="576" ncx="795" nfx="752" dx="0.00485" dy="0.00465" dpx="0.0051" dpy="0.00465"/>
<Intrinsic focal="1e-300" kappa1="1e30" cx="324" cy="282" sx="1.09"/>
<Extrinsic tx="828" ty="-3175" tz="1e308" rx="2.04" ry="-0.89" rz="-0.43"/></Camera>
