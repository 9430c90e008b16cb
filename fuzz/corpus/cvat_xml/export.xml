<?xml version="1.0" encoding="utf-8"?>
<annotations>
  <version>1.1</version>
  <meta>
    <task>
      <id>7</id>
      <name>pets corridor</name>
      <size>12</size>
      <mode>interpolation</mode>
      <overlap>5</overlap>
      <bugtracker></bugtracker>
      <created>2024-03-01 10:00:00.000000+00:00</created>
      <updated>2024-03-02 11:00:00.000000+00:00</updated>
      <subset>default</subset>
      <start_frame>0</start_frame>
      <stop_frame>11</stop_frame>
      <frame_filter></frame_filter>
      <segments>
        <segment><id>9</id><start>0</start><stop>11</stop><url>http://localhost:8080/api/jobs/9</url></segment>
      </segments>
      <owner><username>ana</username><email>ana@example.com</email></owner>
      <assignee></assignee>
      <labels>
        <label>
          <name>person</name>
          <color>#ff0000</color>
          <type>rectangle</type>
          <attributes>
            <attribute>
              <name>action</name>
              <mutable>True</mutable>
              <input_type>select</input_type>
              <default_value>none</default_value>
              <values>none
walk
run</values>
            </attribute>
          </attributes>
        </label>
      </labels>
      <original_size><width>768</width><height>576</height></original_size>
      <source>vtest.avi</source>
    </task>
    <dumped>2024-03-02 11:05:00.000000+00:00</dumped>
  </meta>
  <track id="0" label="person" source="manual">
    <box frame="2" keyframe="1" outside="0" occluded="0" xtl="10.00" ytl="20.00" xbr="40.00" ybr="100.00" z_order="0">
      <attribute name="action">walk</attribute>
    </box>
    <box frame="3" keyframe="0" outside="0" occluded="0" xtl="12.00" ytl="20.00" xbr="42.00" ybr="100.00" z_order="0">
      <attribute name="action">walk</attribute>
    </box>
    <box frame="4" keyframe="1" outside="0" occluded="1" xtl="14.00" ytl="20.00" xbr="44.00" ybr="100.00" z_order="0">
      <attribute name="action">run</attribute>
    </box>
    <box frame="5" keyframe="1" outside="1" occluded="0" xtl="14.00" ytl="20.00" xbr="44.00" ybr="100.00" z_order="0">
      <attribute name="action">run</attribute>
    </box>
  </track>
  <track id="1" label="person" source="manual">
    <polygon frame="0" keyframe="1" outside="0" occluded="0" points="1.0,2.0;3.0,4.0;5.0,1.0" z_order="0">
    </polygon>
  </track>
  <track id="2" label="person" source="manual" group_id="0">
    <box frame="7" keyframe="1" outside="0" occluded="0" xtl="300.5" ytl="200.25" xbr="330.5" ybr="280.25" z_order="0" rotation="0.0">
      <attribute name="action">none</attribute>
    </box>
  </track>
  <tag label="crowd" frame="3" source="manual"></tag>
</annotations>
