#include "core/editing/review_report_html.h"

#include <cstdio>
#include <sstream>

namespace wildocc {

namespace {
std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Active review time as m:ss (h:mm:ss past the hour): the column is read at a glance.
std::string duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

const char* status_colour(ScanStatus status) {
  switch (status) {
    case ScanStatus::Accepted:
      return "#2e9e44";
    case ScanStatus::Rejected:
      return "#d0312d";
    case ScanStatus::Unreviewed:
      break;
  }
  return "#b8b8b8";
}

constexpr const char* kStyle = R"(body{font:14px/1.4 system-ui,sans-serif;margin:1.5em;color:#222}
h1{font-size:1.4em;margin:0 0 .4em}
.summary{margin:.2em 0 1em}
svg.strip{display:block;width:100%;height:28px;border:1px solid #999;background:#eee}
.legend span{display:inline-block;margin-right:1.2em}
.legend i{display:inline-block;width:.9em;height:.9em;margin-right:.3em;vertical-align:-.1em}
table{border-collapse:collapse;margin-top:1em}
th,td{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}
th{background:#f2f2f2;position:sticky;top:0}
td.n{text-align:right;font-variant-numeric:tabular-nums}
tr.accepted td.s{color:#1d6e2e}
tr.rejected td.s{color:#a31f1b;font-weight:bold}
tr.unreviewed td.s{color:#777}
)";

// "000123: rejected by ana (2026-12-24T09:40:00Z): the wall is cut off"
std::string tooltip(const ReviewRow& r) {
  std::string text = r.stem + ": " + scan_status_name(r.verdict.status);
  if (!r.verdict.user.empty()) text += " by " + r.verdict.user;
  if (!r.verdict.when.empty()) text += " (" + r.verdict.when + ")";
  if (!r.verdict.comment.empty()) text += ": " + r.verdict.comment;
  return text;
}

// One rect a scan, one unit wide in a viewBox as wide as the sequence: the
// strip is stretched to the page's width whatever the number of scans.
void write_strip(std::ostream& out, const std::vector<ReviewRow>& rows) {
  const size_t n = rows.empty() ? 1 : rows.size();
  out << "<svg class=\"strip\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << n
      << " 1\" preserveAspectRatio=\"none\" shape-rendering=\"crispEdges\" role=\"img\" "
         "aria-label=\"review status of each scan, in sequence order\">\n";
  for (size_t i = 0; i < rows.size(); ++i)
    out << "<rect x=\"" << i << "\" y=\"0\" width=\"1\" height=\"1\" fill=\""
        << status_colour(rows[i].verdict.status) << "\"><title>" << html_escape(tooltip(rows[i]))
        << "</title></rect>\n";
  out << "</svg>\n<p class=\"legend\">";
  for (ScanStatus s : {ScanStatus::Unreviewed, ScanStatus::Accepted, ScanStatus::Rejected})
    out << "<span><i style=\"background:" << status_colour(s) << "\"></i>" << scan_status_name(s)
        << "</span>";
  out << "</p>\n";
}

void write_row(std::ostream& out, const ReviewRow& r, bool miou, bool rayiou) {
  const char* status = scan_status_name(r.verdict.status);
  out << "<tr class=\"" << status << "\"><td>" << html_escape(r.stem) << "</td><td class=\"s\">" << status
      << "</td><td>" << html_escape(r.verdict.user) << "</td><td>" << html_escape(r.verdict.when)
      << "</td><td class=\"n\">" << duration(r.seconds) << "</td><td>" << html_escape(r.verdict.comment)
      << "</td><td class=\"n\">" << r.hand_voxels << "</td><td class=\"n\">" << r.prediction_voxels
      << "</td><td class=\"n\">" << r.queue_done << "</td><td class=\"n\">" << r.queue_skipped << "</td>";
  if (miou) out << "<td class=\"n\">" << (r.miou ? fixed(*r.miou, 3) : "") << "</td>";
  if (rayiou) out << "<td class=\"n\">" << (r.rayiou ? fixed(*r.rayiou, 3) : "") << "</td>";
  out << "</tr>\n";
}

// The score columns appear only when some scan has a score (eval --per-scan's CSV in the folder).
void write_table(std::ostream& out, const std::vector<ReviewRow>& rows) {
  bool miou = false, rayiou = false;
  for (const ReviewRow& r : rows) miou |= r.miou.has_value(), rayiou |= r.rayiou.has_value();
  out << "<table>\n<thead><tr><th>scan</th><th>status</th><th>reviewer</th><th>when "
         "(UTC)</th><th>time</th><th>comment</th>"
         "<th>voxels changed by hand</th><th>voxels from accepted predictions</th><th>queue "
         "done</th><th>queue skipped</th>";
  if (miou) out << "<th>mIoU</th>";
  if (rayiou) out << "<th>RayIoU</th>";
  out << "</tr></thead>\n<tbody>\n";
  for (const ReviewRow& r : rows) write_row(out, r, miou, rayiou);
  out << "</tbody>\n</table>\n";
}
}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string review_report_html(const std::vector<ReviewRow>& rows, const std::string& title) {
  std::string summary = review_summary(rows);
  while (!summary.empty() && summary.back() == '\n') summary.pop_back();
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Review campaign: "
      << html_escape(title) << "</title>\n<style>\n"
      << kStyle << "</style>\n</head>\n<body>\n<h1>Review campaign: " << html_escape(title)
      << "</h1>\n<p class=\"summary\">" << html_escape(summary) << "</p>\n";
  write_strip(out, rows);
  write_table(out, rows);
  out << "</body>\n</html>\n";
  return out.str();
}

}  // namespace wildocc
