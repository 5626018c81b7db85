#pragma once
// What compare writes for CI systems: JUnit XML (one test case per frame,
// the measures in the message, the diff image as an attachment; valid
// against the Jenkins xunit plugin's junit-10.xsd, which GitLab and Jenkins
// read) and a JSON summary (docs/ci.md documents both).
#include <string>

#include "compare/compare.h"

namespace locshade::compare {

// The JUnit XML text: <testsuites>, a <testsuite> per shot (its properties:
// goldens, run, both devices, the thresholds, whether the log or scene
// changed), a <testcase name="frame NNNN"> per frame; a failing frame has a
// <failure message="..."> and its diff image as a
// "[[ATTACHMENT|path]]" line in <system-out> (absolute, or relative to
// options.attachmentBase).
std::string junitXml(const CompareResult& result, const CompareOptions& options);

// The JSON summary (format 1): thresholds, per shot and frame every measure,
// the verdicts, the diff images relative to options.out, the times.
std::string summaryJson(const CompareResult& result, const CompareOptions& options);

// One frame's measures in a line: "1.5 % of covered pixels changed class
// (...), 2.1 % beyond 2/255, largest difference 153/255, PSNR 31.2 dB, of
// 40,210 covered pixels", or "identical files".
std::string measuresLine(const FrameResult& frame, const Thresholds& thresholds);

// Writes result.junit and result.summary, each atomically.
void writeReports(const CompareResult& result, const CompareOptions& options);

// `text` made safe for XML 1.0 character data and attribute values: markup
// characters escaped, control characters XML cannot hold and bytes that are
// not UTF-8 replaced by '?'.
std::string xmlEscape(std::string_view text);

}  // namespace locshade::compare
