#include "robot/xml_scan.h"

#include <gtest/gtest.h>

// tags, attributes, lines and nesting in document order; comments, declarations, CDATA skipped
TEST(XmlScan, ElementsInOrderWithLines) {
  const std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<!-- a <joint name=\"hidden\"/> in a comment -->\n"
      "<robot name='r'>\n"
      "  <joint name=\"j&amp;k\" type=\"fixed\">\n"
      "    <parent link=\"a\"/><child\n link = \"b\" />\n"
      "  </joint>\n"
      "  <![CDATA[ <link name=\"nope\"/> ]]>\n"
      "  <link name=\"a\"></link >\n"
      "</robot>\n";
  std::vector<robot::XmlElement> els;
  std::string err;
  ASSERT_TRUE(robot::scan_xml(xml, els, err)) << err;
  ASSERT_EQ(els.size(), 5u);
  EXPECT_EQ(els[0].tag, "robot");
  EXPECT_EQ(els[0].line, 3);
  EXPECT_EQ(els[0].depth, 0);
  EXPECT_EQ(*els[0].attr("name"), "r");
  EXPECT_EQ(els[1].tag, "joint");
  EXPECT_EQ(*els[1].attr("name"), "j&k");
  EXPECT_EQ(els[1].line, 4);
  EXPECT_EQ(els[1].parent, 0);
  EXPECT_EQ(els[2].tag, "parent");
  EXPECT_EQ(els[2].depth, 2);
  EXPECT_EQ(els[3].tag, "child");
  EXPECT_EQ(*els[3].attr("link"), "b");
  EXPECT_EQ(els[3].parent, 1);
  EXPECT_EQ(els[4].tag, "link");
  EXPECT_EQ(els[4].line, 9);  // the line break inside <child> counts
  EXPECT_EQ(els[4].parent, 0);
  EXPECT_EQ(els[4].attr("type"), nullptr);
}

// structures the scan cannot follow are reported with a reason and a line
TEST(XmlScan, RejectsBrokenStructure) {
  std::vector<robot::XmlElement> els;
  std::string err;
  EXPECT_FALSE(robot::scan_xml("<robot>\n<link name=\"a\">\n</robot>", els, err));
  EXPECT_NE(err.find("line 3: unexpected </robot> while <link> of line 2 is open"), std::string::npos) << err;
  EXPECT_FALSE(robot::scan_xml("<robot><link name=\"a\"/>", els, err));
  EXPECT_NE(err.find("<robot> of line 1 is never closed"), std::string::npos) << err;
  EXPECT_FALSE(robot::scan_xml("<robot><!-- open </robot>", els, err));
  EXPECT_NE(err.find("unterminated comment"), std::string::npos) << err;
  EXPECT_FALSE(robot::scan_xml("<robot name=\"x></robot>", els, err));
  EXPECT_NE(err.find("malformed start tag <robot>"), std::string::npos) << err;
  EXPECT_FALSE(robot::scan_xml("<a/><b/>", els, err));
  EXPECT_NE(err.find("second document element <b>"), std::string::npos) << err;
  EXPECT_FALSE(robot::scan_xml("  ", els, err));
  EXPECT_NE(err.find("no element"), std::string::npos) << err;
}
