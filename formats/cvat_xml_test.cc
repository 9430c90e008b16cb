// CVAT for video 1.1 files in the structure CVAT's documentation gives (the
// XML annotation format page, video tasks), written by hand: what CVAT
// exports, what a person writes with keyframes only, and broken files.
#include <gtest/gtest.h>

#include "formats/cvat_xml.h"

namespace vidx {
namespace {

// As CVAT exports a video task: meta with the task's fields, every frame of
// a track listed (interpolated frames keyframe="0"), the track closed by an
// outside keyframe, a mutable select attribute, and a polygon track that is
// not a box track.
const char* kCvatExport = R"(<?xml version="1.0" encoding="utf-8"?>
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
)";

TEST(CvatXml, ReadsACvatExport) {
  auto a = ParseCvatXml(kCvatExport, "export.xml");
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->video, "vtest.avi");
  EXPECT_EQ(a->width, 768);
  EXPECT_EQ(a->height, 576);
  EXPECT_EQ(a->frame_count, 12);
  ASSERT_EQ(a->tracks.size(), 2u);  // The polygon track is not a box track.
  const Track& t = a->tracks[0];
  EXPECT_EQ(t.local_id, 1);
  EXPECT_EQ(t.kind, "person");
  ASSERT_EQ(t.points.size(), 3u);  // Frames 2, 3, 4; frame 5 is outside.
  EXPECT_EQ(t.points[1].frame_index, 3);
  EXPECT_DOUBLE_EQ(t.points[1].box.x, 12);
  EXPECT_DOUBLE_EQ(t.points[1].box.w, 30);
  EXPECT_DOUBLE_EQ(t.points[1].box.h, 80);
  EXPECT_EQ(a->tracks[1].local_id, 3);
  EXPECT_DOUBLE_EQ(a->tracks[1].points[0].box.y, 200.25);
  ASSERT_EQ(a->segments.size(), 2u);  // "none" is no action.
  EXPECT_EQ(a->segments[0].label, "walk");
  EXPECT_EQ(a->segments[0].start_frame, 2);
  EXPECT_EQ(a->segments[0].end_frame, 3);
  EXPECT_EQ(a->segments[1].label, "run");
  EXPECT_EQ(a->segments[1].start_frame, 4);
  EXPECT_EQ(a->segments[1].end_frame, 4);
}

TEST(CvatXml, InterpolatesBetweenKeyframesAsCvatDoes) {
  const char* xml = R"(<annotations><version>1.1</version>
  <track id="4" label="pedestrian">
    <box frame="0" keyframe="1" outside="0" xtl="0" ytl="0" xbr="10" ybr="20"><attribute name="action">walk</attribute></box>
    <box frame="4" keyframe="1" outside="0" xtl="8" ytl="4" xbr="22" ybr="28"/>
    <box frame="6" keyframe="1" outside="1" xtl="8" ytl="4" xbr="22" ybr="28"/>
    <box frame="9" keyframe="1" outside="0" xtl="1" ytl="1" xbr="2" ybr="2"><attribute name="action">none</attribute></box>
  </track></annotations>)";
  auto a = ParseCvatXml(xml, "keys.xml");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->tracks.size(), 1u);
  const Track& t = a->tracks[0];
  ASSERT_EQ(t.points.size(), 7u);           // 0..5 and 9.
  EXPECT_DOUBLE_EQ(t.points[2].box.x, 4);   // Halfway from 0 to 8.
  EXPECT_DOUBLE_EQ(t.points[2].box.w, 12);  // Halfway from 10 to 14.
  EXPECT_DOUBLE_EQ(t.points[5].box.x, 8);   // Kept until the outside keyframe.
  EXPECT_EQ(t.points[6].frame_index, 9);
  // The attribute holds until changed: walk over 0..8 (the frames outside too).
  ASSERT_EQ(a->segments.size(), 1u);
  EXPECT_EQ(a->segments[0].start_frame, 0);
  EXPECT_EQ(a->segments[0].end_frame, 8);
}

TEST(CvatXml, MapsTaskFramesThroughStartFrameAndStep) {
  const char* xml = R"(<annotations><version>1.1</version><meta><task><size>5</size>
  <start_frame>100</start_frame><stop_frame>108</stop_frame><frame_filter>step=2</frame_filter></task></meta>
  <track id="0" label="person"><box frame="1" outside="0" xtl="0" ytl="0" xbr="10" ybr="20"/></track></annotations>)";
  auto a = ParseCvatXml(xml, "step.xml");
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->tracks[0].points[0].frame_index, 102);
  EXPECT_EQ(a->frame_count, 110);
}

TEST(CvatXml, RefusesBrokenFilesWithTheLine) {
  struct Case {
    const char* xml;
    const char* expect;
  };
  for (const Case& c : std::vector<Case>{
           {"<annotations><track id='0'><box frame='1' xtl='0' ytl='0' xbr='10'", ":1: not well-formed XML"},
           {"<Camera><Geometry/></Camera>", "not a CVAT XML file"},
           {"<annotations>\n<track id='0' label='p'>\n<box frame='1' xtl='0' ytl='0' xbr='x' "
            "ybr='5'/></track></annotations>",
            ":3: box xbr"},
           {"<annotations><track id='0' label='p'><box frame='1' xtl='9' ytl='0' xbr='5' "
            "ybr='5'/></track></annotations>",
            "xbr > xtl"},
           {"<annotations><track id='0' label='p'><box frame='1' xtl='0' ytl='0' xbr='5' ybr='5'/>"
            "<box frame='1' xtl='0' ytl='0' xbr='5' ybr='5'/></track></annotations>",
            "two boxes at frame 1"},
           {"<annotations><track id='-1' label='p'><box frame='1' xtl='0' ytl='0' xbr='5' "
            "ybr='5'/></track></annotations>",
            "track id"},
           {"<annotations><track id='0' label='p'><box frame='99999999999' xtl='0' ytl='0' xbr='5' ybr='5'/></track>"
            "</annotations>",
            "box frame"},
           {"<annotations><track id='0' label='p'><box frame='0' xtl='0' ytl='0' xbr='5' ybr='5'/>"
            "<box frame='999999990' xtl='0' ytl='0' xbr='5' ybr='5'/></track></annotations>",
            "boxes in all"},
           {"<annotations><track id='0' label='p'><box frame='0' xtl='0' ytl='0' xbr='5' ybr='5'>"
            "<attribute name='action'>a\tb</attribute></box></track></annotations>",
            "control character"},
       }) {
    auto a = ParseCvatXml(c.xml, "bad.xml");
    ASSERT_FALSE(a.ok()) << c.xml;
    EXPECT_EQ(a.status().code(), Status::Code::kCorrupt);
    EXPECT_NE(a.status().message().find(c.expect), std::string::npos) << a.status().message();
  }
}

TEST(CvatXml, WritesCvatsStructure) {
  VideoAnnotation a;
  a.video = "/videos/vtest.avi";
  a.width = 768;
  a.height = 576;
  a.frame_count = 10;
  Track t;
  t.local_id = 3;
  t.kind = "pedestrian";
  for (int64_t f = 2; f < 5; ++f) {
    TrackPoint p;
    p.frame_index = f;
    p.box = BoxPx{10.0 + f, 20, 30, 80};
    t.points.push_back(p);
  }
  a.tracks = {t};
  ActionSegment s;
  s.track_local_id = 3;
  s.label = "walk";
  s.start_frame = 2;
  s.end_frame = 4;
  a.segments = {s};
  auto xml = FormatCvatXml(a);
  ASSERT_TRUE(xml.ok()) << xml.status().message();
  for (const char* part :
       {"<version>1.1</version>", "<mode>interpolation</mode>", "<stop_frame>9</stop_frame>", "<original_size>",
        "<width>768</width>", "<source>vtest.avi</source>", "<track id=\"2\" label=\"pedestrian\" source=\"auto\">",
        "<box frame=\"2\" keyframe=\"1\" outside=\"0\" occluded=\"0\" xtl=\"12\" ytl=\"20\" "
        "xbr=\"42\" ybr=\"100\" z_order=\"0\">",
        "<attribute name=\"action\">walk</attribute>", "<box frame=\"5\" keyframe=\"1\" outside=\"1\"",
        "<mutable>True</mutable>", "<input_type>select</input_type>"}) {
    EXPECT_NE(xml->find(part), std::string::npos) << part << "\n" << *xml;
  }
}

}  // namespace
}  // namespace vidx
