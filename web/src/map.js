// The ground track on a world map (d3-geo, world-atlas land at 1:110M): pad, landing site, abort
// point and present position, their labels placed clear of each other. d3-geo cuts the track at
// the antimeridian.
import { geoCircle, geoEquirectangular, geoGraticule10, geoPath } from "d3-geo";
import { feature } from "topojson-client";
import land110 from "world-atlas/land-110m.json";

const LAND = feature(land110, land110.objects.land);
const SVGNS = "http://www.w3.org/2000/svg";

function svg(tag, attrs = {}) {
  const e = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
}

export class GroundTrack {
  constructor(container) {
    this.width = 640;
    this.height = 360;
    this.world = false;
    this.root = svg("svg", {
      viewBox: `0 0 ${this.width} ${this.height}`,
      role: "img",
      "aria-label": "Ground track on a world map",
      class: "map",
    });
    this.layers = {};
    for (const name of ["sphere", "graticule", "land", "tracks", "marks"])
      this.root.append((this.layers[name] = svg("g", { class: `map-${name}` })));
    container.append(this.root);
    this.tracks = []; // [{coords: [[lon, lat]], cls}]
    this.marks = []; // [{lon, lat, kind, label}]
  }

  setWorld(world) {
    this.world = world;
    this.render();
  }

  // tracks: [[lon, lat], ...] per run; marks: [{lon, lat, kind: pad|site|abort|now, label}]
  update(tracks, marks) {
    this.tracks = tracks;
    this.marks = marks;
    this.render();
  }

  projection() {
    const p = geoEquirectangular();
    if (this.world) return p.fitExtent([[4, 4], [this.width - 4, this.height - 4]], { type: "Sphere" });
    // The region of the flight: every track point and mark, at least 12 degrees around the pad.
    const pts = this.tracks.flat().concat(this.marks.map((m) => [m.lon, m.lat]));
    const pad = this.marks.find((m) => m.kind === "pad");
    const shapes = [{ type: "MultiPoint", coordinates: pts }];
    if (pad) shapes.push(geoCircle().center([pad.lon, pad.lat]).radius(12)());
    if (!pts.length && !pad) return p.fitExtent([[4, 4], [this.width - 4, this.height - 4]], { type: "Sphere" });
    return p.fitExtent([[24, 24], [this.width - 24, this.height - 24]], {
      type: "GeometryCollection",
      geometries: shapes,
    });
  }

  render() {
    const proj = this.projection();
    const path = geoPath(proj);
    for (const g of Object.values(this.layers)) g.replaceChildren();
    this.layers.sphere.append(svg("path", { d: path({ type: "Sphere" }), class: "sphere" }));
    this.layers.graticule.append(svg("path", { d: path(geoGraticule10()), class: "graticule" }));
    this.layers.land.append(svg("path", { d: path(LAND), class: "land" }));
    this.tracks.forEach((coords, i) => {
      if (coords.length < 2) return;
      const d = path({ type: "LineString", coordinates: coords });
      if (d) this.layers.tracks.append(svg("path", { d, class: `track track-${i}` }));
    });
    const placed = [];
    for (const m of this.marks) {
      const xy = proj([m.lon, m.lat]);
      if (!xy || !Number.isFinite(xy[0])) continue;
      const g = svg("g", { class: `mark mark-${m.kind}`, transform: `translate(${xy[0]},${xy[1]})` });
      const title = svg("title");
      title.textContent = `${m.label}: ${m.lat.toFixed(3)}° N, ${m.lon.toFixed(3)}° E`;
      g.append(title);
      if (m.kind === "now") g.append(svg("circle", { r: 5 }));
      else if (m.kind === "abort") g.append(svg("path", { d: "M-5,-5L5,5M-5,5L5,-5" }));
      else if (m.kind === "site") g.append(svg("path", { d: "M0,-7L6,5L-6,5Z" }));
      else g.append(svg("rect", { x: -4, y: -4, width: 8, height: 8 }));
      const text = svg("text");
      text.textContent = m.label;
      g.append(text);
      this.layers.marks.append(g);
      placed.push({ m, xy, text });
    }
    this.placeLabels(placed);
  }

  // Labels that overlap no other label and no mark: each label (fixed marks first, the moving
  // present position last) takes the first of the offsets around its mark whose box is clear
  // of the boxes placed so far and inside the map, else the one overlapping least.
  placeLabels(placed) {
    const GLYPH = 7, PAD = 2;
    const boxes = placed.map(({ xy }) => ({ x0: xy[0] - GLYPH, y0: xy[1] - GLYPH, x1: xy[0] + GLYPH, y1: xy[1] + GLYPH }));
    const order = [...placed].sort((a, b) => (a.m.kind === "now") - (b.m.kind === "now"));
    for (const { xy, text } of order) {
      const w = text.getComputedTextLength?.() || 6.7 * text.textContent.length;
      let best = null;
      for (const [dx, dy, anchor] of LABEL_OFFSETS) {
        const x0 = xy[0] + dx - (anchor === "end" ? w : anchor === "middle" ? w / 2 : 0);
        const box = { x0: x0 - PAD, y0: xy[1] + dy - ASCENT - PAD, x1: x0 + w + PAD, y1: xy[1] + dy + DESCENT + PAD };
        let cost = boxes.reduce((c, o) => c + overlap(box, o), 0);
        if (box.x0 < 0 || box.x1 > this.width || box.y0 < 0 || box.y1 > this.height) cost += 1e4;
        if (!best || cost < best.cost) best = { cost, dx, dy, anchor, box };
        if (cost === 0) break;
      }
      text.setAttribute("x", best.dx);
      text.setAttribute("y", best.dy);
      text.setAttribute("text-anchor", best.anchor);
      boxes.push(best.box);
    }
  }
}

// The label's box about its baseline (11 px monospace) and the offsets tried, nearest first:
// [dx, dy of the baseline, text-anchor].
const ASCENT = 9, DESCENT = 3;
const LABEL_OFFSETS = [
  [9, -6, "start"], [9, 14, "start"], [-9, -6, "end"], [-9, 14, "end"], [0, -12, "middle"], [0, 21, "middle"],
  [10, 4, "start"], [-10, 4, "end"], [14, -19, "start"], [14, 27, "start"], [-14, -19, "end"], [-14, 27, "end"],
  [0, -25, "middle"], [0, 34, "middle"], [22, -32, "start"], [22, 40, "start"], [-22, -32, "end"], [-22, 40, "end"],
];

function overlap(a, b) {
  const w = Math.min(a.x1, b.x1) - Math.max(a.x0, b.x0), h = Math.min(a.y1, b.y1) - Math.max(a.y0, b.y0);
  return w > 0 && h > 0 ? w * h : 0;
}
