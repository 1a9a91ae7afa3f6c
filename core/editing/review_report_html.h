#pragma once
// The review campaign's report as one HTML page (`wildocc review report
// --html`; docs/label-editing.md, "A review campaign"): self-contained (inline
// CSS, inline SVG, no script, nothing fetched), so that it opens offline and
// can be mailed or archived as one file. It holds the title, review_summary's
// figures, a status strip over the sequence (one thin rect per scan, in
// order: grey unreviewed, green accepted, red rejected, each with a tooltip)
// and the table of review_rows.
#include <string>
#include <vector>

#include "core/editing/review_campaign.h"

namespace wildocc {

// Text escaped for HTML element content and attribute values: & < > " '.
std::string html_escape(const std::string& text);

// The page; `title` names the folder (escaped here like every text).
std::string review_report_html(const std::vector<ReviewRow>& rows, const std::string& title);

}  // namespace wildocc
