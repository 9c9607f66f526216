#include "report_html.h"

#include <sstream>

namespace ct::regression {

std::string htmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  // Three bytes -> four 6-bit digits; the tail is padded with '='.
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

const char* const kStyle = R"CSS(
body { font-family: sans-serif; margin: 1.5em; background: #fafafa; color: #222; }
h1 { margin-bottom: 0.2em; }
.notes { color: #555; margin-top: 0; }
.case { background: #fff; border: 1px solid #ddd; border-radius: 6px; margin: 1em 0; padding: 0.8em 1em; }
.case h2 { margin: 0 0 0.5em 0; font-size: 1.2em; }
.badge { display: inline-block; padding: 0.1em 0.6em; border-radius: 4px; color: #fff; font-size: 0.85em; }
.v-PASS { background: #2e7d32; } .v-WARNING { background: #ef8f00; } .v-other { background: #c62828; }
.images { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
figure { margin: 0; }
figcaption { font-size: 0.85em; color: #555; margin-bottom: 3px; }
img.px { image-rendering: pixelated; display: block; border: 1px solid #ccc; }
.wipe { position: relative; }
.wipe .top { position: absolute; left: 0; top: 0; overflow: hidden; }
.wipe .top img { border-right: 1px solid #f0f; }
.controls { font-size: 0.85em; margin-top: 4px; }
table.stats { border-collapse: collapse; font-size: 0.85em; margin-top: 0.6em; }
table.stats td { border-bottom: 1px solid #eee; padding: 2px 10px 2px 0; vertical-align: top; }
table.stats td:first-child { color: #555; }
.missing { color: #c62828; }
#selftest { color: #555; }
)CSS";

// Flicker: one <img> whose src alternates between the reference and the new image
// (button or automatic at 2 Hz). Wipe: the new image underneath, the reference on top
// clipped to the slider's percentage.
const char* const kScript = R"JS(
function ctShow(id, which) {
  const img = document.getElementById('flick-' + id);
  img.src = img.dataset[which];
  img.dataset.showing = which;
  document.getElementById('flicklabel-' + id).textContent = which === 'ref' ? 'reference' : 'new';
}
function ctToggle(id) {
  const img = document.getElementById('flick-' + id);
  ctShow(id, img.dataset.showing === 'ref' ? 'new' : 'ref');
}
const ctTimers = {};
function ctAuto(id, on) {
  if (ctTimers[id]) { clearInterval(ctTimers[id]); delete ctTimers[id]; }
  if (on) ctTimers[id] = setInterval(function () { ctToggle(id); }, 500);
}
function ctWipe(id, value) {
  document.getElementById('wipetop-' + id).style.width = value + '%';
}
function ctSelfTest() {
  const errors = [];
  const imgs = Array.from(document.images);
  for (const img of imgs) {
    if (!img.complete || img.naturalWidth <= 0) errors.push('image not loaded: ' + (img.id || img.alt));
  }
  const toggles = Array.from(document.querySelectorAll('button.toggle'));
  for (const b of toggles) {
    const img = document.getElementById('flick-' + b.dataset.case);
    // The reference and the new image may be byte-identical (a passing case), so
    // check which one is shown, not only whether the pixels changed.
    const before = img.dataset.showing;
    b.click();
    const after = img.dataset.showing;
    if (before === after || img.getAttribute('src') !== img.dataset[after]) {
      errors.push('toggle did not switch the image: ' + b.dataset.case);
    }
    b.click();
    if (img.dataset.showing !== before || img.getAttribute('src') !== img.dataset[before]) {
      errors.push('toggle did not come back: ' + b.dataset.case);
    }
  }
  const sliders = Array.from(document.querySelectorAll('input.wipe-slider'));
  for (const s of sliders) {
    const top = document.getElementById('wipetop-' + s.dataset.case);
    const widths = [];
    for (const v of [0, 100, 50]) {
      s.value = v;
      s.dispatchEvent(new Event('input'));
      widths.push(top.getBoundingClientRect().width);
    }
    if (!(widths[0] < 1 && widths[1] > widths[2] && widths[2] > widths[0])) {
      errors.push('slider did not wipe: ' + s.dataset.case + ' ' + widths.join(','));
    }
  }
  const out = document.getElementById('selftest');
  out.textContent = errors.length === 0
      ? 'PASS ' + imgs.length + ' images, ' + toggles.length + ' toggles, ' + sliders.length + ' sliders'
      : 'FAIL ' + errors.join('; ');
}
window.addEventListener('load', function () {
  if (location.hash === '#selftest') ctSelfTest();
});
)JS";

std::string verdictClass(const std::string& verdict) {
  return verdict == "PASS" || verdict == "WARNING" ? "v-" + verdict : "v-other";
}

void figure(std::ostringstream& s, const std::string& caption, const std::string& uri, const std::string& id,
            int w, int h) {
  s << "<figure><figcaption>" << htmlEscape(caption) << "</figcaption>";
  if (uri.empty()) {
    s << "<div class=\"missing\">missing</div>";
  } else {
    s << "<img class=\"px\" id=\"" << id << "\" alt=\"" << htmlEscape(caption) << "\" width=\"" << w
      << "\" height=\"" << h << "\" src=\"" << uri << "\">";
  }
  s << "</figure>\n";
}

void caseRow(std::ostringstream& s, const ReportCase& c, int index) {
  const std::string id = std::to_string(index);
  // Shown 2x (pixelated) so single-pixel differences are visible and the three fit a row.
  const int w = c.width * 2, h = c.height * 2;
  s << "<section class=\"case\" id=\"case-" << htmlEscape(c.name) << "\">\n<h2>" << htmlEscape(c.name)
    << " <span class=\"badge " << verdictClass(c.verdict) << "\">" << htmlEscape(c.verdict) << "</span></h2>\n";
  if (!c.message.empty()) s << "<p class=\"missing\">" << htmlEscape(c.message) << "</p>\n";
  s << "<div class=\"images\">\n";
  figure(s, "reference", c.refUri, "ref-" + id, w, h);
  figure(s, "new", c.newUri, "new-" + id, w, h);
  figure(s, "diff (magma heat map)", c.diffUri, "diff-" + id, w, h);
  if (!c.refUri.empty() && !c.newUri.empty()) {
    s << "<figure><figcaption>flicker: <span id=\"flicklabel-" << id << "\">reference</span></figcaption>"
      << "<img class=\"px\" id=\"flick-" << id << "\" alt=\"flicker " << htmlEscape(c.name) << "\" width=\"" << w
      << "\" height=\"" << h << "\" src=\"" << c.refUri << "\" data-ref=\"" << c.refUri << "\" data-new=\""
      << c.newUri << "\" data-showing=\"ref\">"
      << "<div class=\"controls\"><button class=\"toggle\" data-case=\"" << id << "\" onclick=\"ctToggle('" << id
      << "')\">toggle reference/new</button> <label><input type=\"checkbox\" onchange=\"ctAuto('" << id
      << "', this.checked)\"> flicker</label></div></figure>\n";
    s << "<figure><figcaption>wipe: reference (left) / new (right)</figcaption><div class=\"wipe\" style=\"width:"
      << w << "px;height:" << h << "px\">"
      << "<img class=\"px\" id=\"wipebase-" << id << "\" alt=\"wipe new\" width=\"" << w << "\" height=\"" << h
      << "\" src=\"" << c.newUri << "\">"
      << "<div class=\"top\" id=\"wipetop-" << id << "\" style=\"width:50%;height:" << h << "px\">"
      << "<img class=\"px\" id=\"wipetopimg-" << id << "\" alt=\"wipe reference\" width=\"" << w << "\" height=\""
      << h << "\" src=\"" << c.refUri << "\"></div></div>"
      << "<div class=\"controls\"><input type=\"range\" class=\"wipe-slider\" data-case=\"" << id
      << "\" min=\"0\" max=\"100\" value=\"50\" style=\"width:" << w << "px\" oninput=\"ctWipe('" << id
      << "', this.value)\"></div></figure>\n";
  }
  s << "</div>\n";
  if (!c.stats.empty()) {
    s << "<table class=\"stats\">\n";
    for (const auto& [label, value] : c.stats) {
      s << "<tr><td>" << htmlEscape(label) << "</td><td>" << htmlEscape(value) << "</td></tr>\n";
    }
    s << "</table>\n";
  }
  s << "</section>\n";
}

}  // namespace

std::string reportHtml(const std::string& title, const std::string& notes, const std::vector<ReportCase>& cases) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << htmlEscape(title)
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << htmlEscape(title) << "</h1>\n"
    << "<p class=\"notes\">" << htmlEscape(notes) << "</p>\n<pre id=\"selftest\">selftest: open with #selftest</pre>\n";
  for (std::size_t i = 0; i < cases.size(); ++i) caseRow(s, cases[i], static_cast<int>(i));
  s << "<script>" << kScript << "</script>\n</body>\n</html>\n";
  return s.str();
}

}  // namespace ct::regression
