<annotations><version>1.1</version><meta><task><size>5</size><start_frame>100</start_frame><frame_filter>step=2</frame_filter></task></meta>
<track id="4" label="pedestrian">
<box frame="0" keyframe="1" outside="0" xtl="0" ytl="0" xbr="10" ybr="20"><attribute name="action">walk</attribute></box>
<box frame="4" keyframe="1" outside="0" xtl="8" ytl="4" xbr="22" ybr="28"/>
<box frame="6" keyframe="1" outside="1" xtl="8" ytl="4" xbr="22" ybr="28"/>
<box frame="9" keyframe="1" outside="0" xtl="1" ytl="1" xbr="2" ybr="2"><attribute name="action">none</attribute></box>
</track></annotations>
