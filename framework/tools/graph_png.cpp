#include "graph_png.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tether::cli {

namespace {

const cv::Scalar kBackground(255, 255, 255), kFill(250, 242, 232), kBorder(51, 51, 51),
    kText(20, 20, 20), kPlugin(85, 85, 85), kEdge(85, 85, 85), kLabel(68, 68, 68),
    kBand(252, 248, 244), kBandBorder(168, 95, 31), kDds(168, 95, 31);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

struct Box {
  int index = 0, rank = 0;
  std::string name, plugin;
  std::vector<std::string> ins, outs;
  double x = 0, y = 0, w = 0, h = 0, in_w = 0, mid_w = 0, out_w = 0, bary = 0;
  double port_y(const std::vector<std::string>& list, const std::string& port) const {
    const auto it = std::find(list.begin(), list.end(), port);
    const double i = it == list.end() ? 0 : static_cast<double>(it - list.begin());
    return y + (i + 0.5) * (h / static_cast<double>(std::max<size_t>(list.size(), 1)));
  }
};

/// Text metrics and drawing at one scale: sizes in picture pixels.
struct Pen {
  double s;
  double font() const { return 0.42 * s; }
  int thick(bool bold = false) const { return std::max(1, static_cast<int>(std::lround((bold ? 1.6 : 1.0) * s * 0.75))); }
  int width(const std::string& t, bool bold = false, double rel = 1.0) const {
    int base = 0;
    return cv::getTextSize(t, kFont, font() * rel, thick(bold), &base).width;
  }
  int height() const {
    int base = 0;
    return cv::getTextSize("Ag", kFont, font(), thick(), &base).height;
  }
  void text(cv::Mat& m, const std::string& t, double x, double y, const cv::Scalar& c,
            bool bold = false, bool centred = false, double rel = 1.0) const {
    const int w = width(t, bold, rel);
    const cv::Point at(static_cast<int>(std::lround(centred ? x - w / 2.0 : x)),
                       static_cast<int>(std::lround(y)));
    cv::putText(m, t, at, kFont, font() * rel, c, thick(bold), cv::LINE_AA);
  }
};

cv::Point pt(double x, double y) {
  return {static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))};
}

std::vector<cv::Point2d> bezier(cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d d) {
  std::vector<cv::Point2d> out;
  const int n = 40;
  for (int i = 0; i <= n; ++i) {
    const double t = i / static_cast<double>(n), u = 1 - t;
    out.push_back(u * u * u * a + 3 * u * u * t * b + 3 * u * t * t * c + t * t * t * d);
  }
  return out;
}

void polyline(cv::Mat& m, const std::vector<cv::Point2d>& p, const cv::Scalar& c, int thick,
              bool dashed, double dash) {
  double run = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    const double len = cv::norm(p[i] - p[i - 1]);
    if (!dashed) {
      cv::line(m, pt(p[i - 1].x, p[i - 1].y), pt(p[i].x, p[i].y), c, thick, cv::LINE_AA);
      continue;
    }
    // Dashes of `dash` on, 0.6 dash off, carried over from segment to segment.
    double done = 0;
    while (len - done > 1e-6) {
      const double period = dash * 1.6, phase = std::fmod(run, period);
      const bool on = phase < dash;
      const double step = std::max(1e-3, std::min(len - done, on ? dash - phase : period - phase));
      if (on) {
        const cv::Point2d a = p[i - 1] + (p[i] - p[i - 1]) * (done / len);
        const cv::Point2d b = p[i - 1] + (p[i] - p[i - 1]) * ((done + step) / len);
        cv::line(m, pt(a.x, a.y), pt(b.x, b.y), c, thick, cv::LINE_AA);
      }
      done += step;
      run += step;
    }
  }
}

void arrow_head(cv::Mat& m, cv::Point2d tip, cv::Point2d from, double size, const cv::Scalar& c) {
  cv::Point2d d = tip - from;
  const double n = cv::norm(d);
  d = n > 0 ? d / n : cv::Point2d(1, 0);
  const cv::Point2d side(-d.y, d.x);
  const cv::Point2d base = tip - d * size;
  const std::vector<cv::Point> tri = {pt(tip.x, tip.y), pt(base.x + side.x * size * 0.45, base.y + side.y * size * 0.45),
                                      pt(base.x - side.x * size * 0.45, base.y - side.y * size * 0.45)};
  cv::fillConvexPoly(m, tri, c, cv::LINE_AA);
}

}  // namespace

cv::Vec3b graph_node_fill() {
  return {static_cast<uchar>(kFill[0]), static_cast<uchar>(kFill[1]), static_cast<uchar>(kFill[2])};
}

GraphPicture draw_graph(const Graph& g, double scale) {
  const Pen pen{scale};
  const double port_h = 20 * scale, col_gap = 100 * scale, row_gap = 30 * scale,
               pad = 20 * scale, text_pad = 7 * scale;
  std::vector<Box> boxes(g.nodes.size());
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    const GraphNode& n = g.nodes[i];
    Box& b = boxes[i];
    b.index = static_cast<int>(i);
    b.name = n.desc.name;
    b.plugin = "(" + n.desc.plugin + ")";
    for (const auto& p : n.spec.inputs()) b.ins.push_back(p.name);
    for (const auto& p : n.spec.outputs()) b.outs.push_back(p.name);
    auto field = [&](const std::vector<std::string>& list) {
      int w = 0;
      for (const auto& p : list) w = std::max(w, pen.width(p));
      return list.empty() ? 0.0 : w + 2 * text_pad;
    };
    b.in_w = field(b.ins);
    b.out_w = field(b.outs);
    b.mid_w = std::max({pen.width(b.name, true), pen.width(b.plugin), static_cast<int>(60 * scale)}) +
              2 * text_pad;
    b.w = b.in_w + b.mid_w + b.out_w;
    b.h = static_cast<double>(std::max<size_t>({b.ins.size(), b.outs.size(), 2})) * port_h;
  }
  // Columns: the longest path over the forward edges, in topological order.
  for (int i : g.topo_order)
    for (const auto& e : g.edges)
      if (!e.desc.delayed && e.from == i) boxes[e.to].rank = std::max(boxes[e.to].rank, boxes[i].rank + 1);
  std::vector<std::vector<Box*>> ranks;
  for (int i : g.topo_order) {
    Box& b = boxes[i];
    if (static_cast<int>(ranks.size()) <= b.rank) ranks.resize(b.rank + 1);
    ranks[b.rank].push_back(&b);
  }
  // Order in each column: a few sweeps of the neighbours' mean position.
  std::vector<double> pos(boxes.size());
  auto set_pos = [&] {
    for (auto& r : ranks)
      for (size_t k = 0; k < r.size(); ++k) pos[r[k]->index] = static_cast<double>(k);
  };
  set_pos();
  for (int sweep = 0; sweep < 6; ++sweep) {
    const bool forward = sweep % 2 == 0;
    for (size_t k = 0; k + 1 < ranks.size(); ++k) {
      auto& r = forward ? ranks[k + 1] : ranks[ranks.size() - 2 - k];
      for (Box* b : r) {
        double sum = 0;
        int count = 0;
        for (const auto& e : g.edges) {
          if (e.desc.delayed) continue;
          if (forward && e.to == b->index) sum += pos[e.from], ++count;
          if (!forward && e.from == b->index) sum += pos[e.to], ++count;
        }
        b->bary = count ? sum / count : pos[b->index];
      }
      std::stable_sort(r.begin(), r.end(), [](const Box* a, const Box* b) { return a->bary < b->bary; });
      for (size_t j = 0; j < r.size(); ++j) pos[r[j]->index] = static_cast<double>(j);
    }
  }
  const double label_h = pen.height() + 4 * scale;
  // A graph split across machines: a band per machine, one above the other, its nodes in the
  // columns they would have anyway; edges between bands are the DDS topics.
  // (One machine's part, `--machine`: only the machines that have nodes in it.)
  std::vector<std::string> machines;
  for (const auto& m : g.machines)
    for (const auto& n : g.nodes)
      if (n.desc.machine == m) {
        machines.push_back(m);
        break;
      }
  const size_t nbands = std::max<size_t>(machines.size(), 1);
  std::vector<size_t> band(boxes.size(), 0);
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t m = 0; m < machines.size(); ++m)
      if (g.nodes[i].desc.machine == machines[m]) band[i] = m;
  for (auto& r : ranks)
    std::stable_sort(r.begin(), r.end(),
                     [&](const Box* a, const Box* b) { return band[a->index] < band[b->index]; });
  const double title_h = machines.empty() ? 0 : pen.height() + 12 * scale,
               band_gap = machines.empty() ? 0 : 40 * scale;
  // Coordinates: columns left to right, each centred vertically in its band.
  std::vector<std::vector<double>> col_h(nbands, std::vector<double>(ranks.size(), 0));
  std::vector<double> tallest(nbands, 0), band_top(nbands, 0);
  for (size_t k = 0; k < ranks.size(); ++k) {
    std::vector<int> count(nbands, 0);
    for (Box* b : ranks[k]) {
      col_h[band[b->index]][k] += b->h + (count[band[b->index]]++ ? row_gap : 0);
    }
    for (size_t m = 0; m < nbands; ++m) tallest[m] = std::max(tallest[m], col_h[m][k]);
  }
  double top = pad + label_h;
  for (size_t m = 0; m < nbands; ++m) {
    band_top[m] = top;
    top += title_h + tallest[m] + band_gap;
  }
  auto crosses = [&](const GraphEdge& e) { return band[e.from] != band[e.to]; };
  auto label_of = [](const GraphEdge& e) {
    std::string text = e.type;
    if (e.desc.policy != QueuePolicy::Block) text += std::string(" ") + to_string(e.desc.policy);
    return text;
  };
  // The gap after a column holds the labels of the edges that leave it.
  std::vector<double> gap(ranks.size(), col_gap);
  for (const auto& e : g.edges)
    if (!e.desc.delayed && boxes[e.to].rank > boxes[e.from].rank)
      gap[boxes[e.from].rank] = std::max(gap[boxes[e.from].rank], pen.width(label_of(e), false, 0.9) + 30 * scale);
  double x = pad + (machines.empty() ? 0 : 10 * scale);
  for (size_t k = 0; k < ranks.size(); ++k) {
    double col_w = 0;
    for (Box* b : ranks[k]) col_w = std::max(col_w, b->w);
    std::vector<double> y(nbands);
    for (size_t m = 0; m < nbands; ++m)
      y[m] = band_top[m] + title_h + (tallest[m] - col_h[m][k]) / 2;
    for (Box* b : ranks[k]) {
      b->x = x + (col_w - b->w) / 2;
      b->y = y[band[b->index]];
      y[band[b->index]] += b->h + row_gap;
    }
    x += col_w + gap[k];
  }
  const double width = std::max(x - (ranks.empty() ? 0 : gap.back()) + pad +
                                    (machines.empty() ? 0 : 10 * scale),
                                2 * pad + 1);
  double height = top - band_gap + pad;
  // Feedback edges run back below the nodes: room for them and their labels.
  for (const auto& e : g.edges) {
    const Box &a = boxes[e.from], &b = boxes[e.to];
    if (b.x <= a.x + a.w && band[e.from] == band[e.to]) height = std::max(height, std::max(a.y + a.h, b.y + b.h) + 34 * scale + label_h + pad);
  }

  GraphPicture pic;
  pic.image = cv::Mat(static_cast<int>(std::ceil(height)), static_cast<int>(std::ceil(width)), CV_8UC3, kBackground);
  cv::Mat& m = pic.image;
  const int line = std::max(1, static_cast<int>(std::lround(scale * 0.9)));
  // Edges first, so that the records cover any curve that crosses them.
  struct Label {
    std::string text;
    double x, y;
  };
  std::vector<Label> labels;
  for (size_t bi = 0; bi < machines.size(); ++bi) {  // the machines' bands, under everything
    const cv::Rect r(pt(pad / 2, band_top[bi] - 6 * scale),
                     pt(width - pad / 2, band_top[bi] + title_h + tallest[bi] + 10 * scale));
    cv::rectangle(m, r, kBand, cv::FILLED);
    cv::rectangle(m, r, kBandBorder, line, cv::LINE_AA);
    pen.text(m, machines[bi] + (g.machine == machines[bi] ? " (this process)" : ""),
             pad / 2 + 8 * scale, band_top[bi] + pen.height() + 2 * scale, kBandBorder, true);
  }
  for (const auto& e : g.edges) {
    const Box &a = boxes[e.from], &b = boxes[e.to];
    const double x1 = a.x + a.w, y1 = a.port_y(a.outs, e.desc.from_port);
    const double x2 = b.x, y2 = b.port_y(b.ins, e.desc.to_port);
    std::vector<cv::Point2d> curve;
    double lx, ly;
    if (x2 > x1) {
      const double k = std::max((x2 - x1) / 2, 30 * scale);
      curve = bezier({x1, y1}, {x1 + k, y1}, {x2 - k, y2}, {x2, y2});
      lx = (x1 + x2) / 2;
      ly = (y1 + y2) / 2 - 5 * scale;
      if (b.rank > a.rank + 1) {  // over the columns between: labelled in the gap before b
        lx = x2 - gap[b.rank - 1] / 2;
        ly = y2 - 5 * scale;
      }
    } else {
      const double low = std::max(a.y + a.h, b.y + b.h) + 30 * scale;
      curve = bezier({x1, y1}, {x1 + 60 * scale, low}, {x2 - 60 * scale, low}, {x2, y2});
      lx = (x1 + x2) / 2;
      ly = std::max(a.y + a.h, b.y + b.h) + 24 * scale + label_h;
    }
    const bool dds = crosses(e);
    polyline(m, curve, dds ? kDds : kEdge, dds ? 2 * line : line, e.desc.delayed, 6 * scale);
    arrow_head(m, curve.back(), curve[curve.size() - 3], 9 * scale, dds ? kDds : kEdge);
    labels.push_back({label_of(e), lx, ly});
  }
  for (const Box& b : boxes) {
    const cv::Rect r(pt(b.x, b.y), pt(b.x + b.w, b.y + b.h));
    cv::rectangle(m, r, kFill, cv::FILLED);
    cv::rectangle(m, r, kBorder, line, cv::LINE_AA);
    const int th = pen.height();
    auto ports = [&](const std::vector<std::string>& list, double x0, double w) {
      const double step = b.h / static_cast<double>(list.size());
      for (size_t i = 0; i < list.size(); ++i) {
        if (i) cv::line(m, pt(x0, b.y + i * step), pt(x0 + w, b.y + i * step), kBorder, line, cv::LINE_AA);
        pen.text(m, list[i], x0 + text_pad, b.y + (i + 0.5) * step + th / 2.0, kText);
      }
    };
    if (b.in_w > 0) {
      cv::line(m, pt(b.x + b.in_w, b.y), pt(b.x + b.in_w, b.y + b.h), kBorder, line, cv::LINE_AA);
      ports(b.ins, b.x, b.in_w);
    }
    if (b.out_w > 0) {
      cv::line(m, pt(b.x + b.w - b.out_w, b.y), pt(b.x + b.w - b.out_w, b.y + b.h), kBorder, line, cv::LINE_AA);
      ports(b.outs, b.x + b.w - b.out_w, b.out_w);
    }
    const double cx = b.x + b.in_w + b.mid_w / 2, cy = b.y + b.h / 2;
    pen.text(m, b.name, cx, cy - 3 * scale, kText, true, true);
    pen.text(m, b.plugin, cx, cy + th + 3 * scale, kPlugin, false, true);
    pic.boxes.push_back({b.name, r});
  }
  for (const Label& l : labels) {  // on top: a label may overlap a curve, never hide behind one
    const int w = pen.width(l.text, false, 0.9), h = pen.height();
    cv::rectangle(m, pt(l.x - w / 2.0 - 2 * scale, l.y - h - 2 * scale), pt(l.x + w / 2.0 + 2 * scale, l.y + 3 * scale),
                  kBackground, cv::FILLED);
    pen.text(m, l.text, l.x, l.y, kLabel, false, true, 0.9);
  }
  return pic;
}

GraphPicture write_graph_png(const Graph& g, const std::string& path, double scale) {
  GraphPicture pic = draw_graph(g, scale);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", pic.image, bytes))
    throw std::runtime_error("cannot encode the picture of the graph as PNG");
  std::ofstream f(path, std::ios::binary);
  if (f) f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  return pic;
}

}  // namespace tether::cli
