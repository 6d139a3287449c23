/* rotorbeam: the report's interactive figures (docs/figures.md).
 *
 * Draws the line plots whose data the page embeds as JSON (in script elements of
 * type application/json and class rb-plot-data, written by
 * rotorbeam/report/interactive.py) on canvases: linear and log axes, wheel zoom
 * about the cursor once the plot is clicked (until then the wheel scrolls the page;
 * shift + wheel: vertical only), drag to pan,
 * double-click to reset, a readout of the nearest point with its units, a legend
 * whose entries show and hide their series. Plain JavaScript, no library, no
 * network. The data are drawn as given: every point of a non-uniform speed grid.
 * A figure is shown only once it is drawn; until then (and without script, and
 * in print) the page shows its static image.
 */
(function () {
  "use strict";

  var MARGIN = { left: 76, right: 28, top: 10, bottom: 40 };
  var NARROW = 420; // panels narrower than this (px) get a narrower left margin
  var NARROW_LEFT = 58;
  var HOVER_PX = 24; // the readout names the nearest point within this distance
  var RPM = (2 * Math.PI) / 60; // rad/s per rpm
  var FONT = '11px "DejaVu Sans", "Segoe UI", Helvetica, Arial, sans-serif';
  var figures = {};

  function finite(v) {
    return typeof v === "number" && isFinite(v);
  }

  function trim(text) {
    return text.indexOf(".") < 0 ? text : text.replace(/0+$/, "").replace(/\.$/, "");
  }

  /* A number with `digits` significant digits, as Python's "%.6g" writes it. */
  function fmt(v, digits) {
    digits = digits || 6;
    if (typeof v === "string") return v;
    if (!finite(v)) return "–";
    if (v === 0) return "0";
    var parts = v.toExponential(digits - 1).split("e");
    var exp = parseInt(parts[1], 10);
    if (exp < -4 || exp >= digits) {
      var size = Math.abs(exp);
      return trim(parts[0]) + "e" + (exp < 0 ? "-" : "+") + (size < 10 ? "0" : "") + size;
    }
    return trim(v.toFixed(Math.max(0, digits - 1 - exp)));
  }

  function element(tag, css, text) {
    var node = document.createElement(tag);
    if (css) node.className = css;
    if (text !== undefined) node.textContent = text;
    return node;
  }

  /* --- an axis: the range shown and its map to pixels ----------------------------- */

  function Axis(scale) {
    this.log = scale === "log";
    this.lo = this.log ? 1 : 0;
    this.hi = this.log ? 10 : 1;
    this.a = 0; // pixel of lo
    this.b = 1; // pixel of hi
  }
  Axis.prototype.t = function (v) {
    return this.log ? Math.log(v) / Math.LN10 : v;
  };
  Axis.prototype.u = function (t) {
    return this.log ? Math.pow(10, t) : t;
  };
  Axis.prototype.valid = function (v) {
    return finite(v) && (!this.log || v > 0);
  };
  Axis.prototype.px = function (v) {
    var lo = this.t(this.lo);
    return this.a + ((this.t(v) - lo) / (this.t(this.hi) - lo)) * (this.b - this.a);
  };
  Axis.prototype.value = function (p) {
    var lo = this.t(this.lo);
    return this.u(lo + ((p - this.a) / (this.b - this.a)) * (this.t(this.hi) - lo));
  };
  Axis.prototype.set = function (lo, hi) {
    if (!this.valid(lo) || !this.valid(hi)) return false;
    var tl = this.t(Math.min(lo, hi));
    var th = this.t(Math.max(lo, hi));
    var mid = 0.5 * (tl + th);
    var least = Math.max(Math.abs(mid) * 1e-12, 1e-300); // never narrower than round-off
    if (th - tl < least) {
      tl = mid - 0.5 * least;
      th = mid + 0.5 * least;
    }
    if (!finite(this.u(tl)) || !finite(this.u(th))) return false;
    this.lo = this.u(tl);
    this.hi = this.u(th);
    return true;
  };
  Axis.prototype.zoom = function (factor, p) {
    var c = this.t(this.value(p));
    var lo = this.t(this.lo);
    var hi = this.t(this.hi);
    this.set(this.u(c + (lo - c) * factor), this.u(c + (hi - c) * factor));
  };
  Axis.prototype.pan = function (dp) {
    var lo = this.t(this.lo);
    var hi = this.t(this.hi);
    var d = (dp / (this.b - this.a)) * (hi - lo);
    this.set(this.u(lo - d), this.u(hi - d));
  };

  function niceStep(span, count) {
    var raw = span / count;
    var p = Math.pow(10, Math.floor(Math.log(raw) / Math.LN10));
    var m = raw / p;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
  }

  /* A tick's value with the digits its step needs (whole numbers below 1e6 in full). */
  function tickLabel(v, step) {
    if (Math.abs(v) < step * 1e-9) return "0";
    var magnitude = Math.floor(Math.log(Math.abs(v)) / Math.LN10 + 1e-12);
    var digits = magnitude - Math.floor(Math.log(step) / Math.LN10 + 1e-9) + 1;
    if (magnitude >= 0 && magnitude < 6) digits = Math.max(digits, magnitude + 1);
    return fmt(v, Math.min(15, Math.max(1, digits)));
  }

  /* Ticks `{v, label}`: decades on a log axis that spans more than one, else round
   * steps (multiples of `base` when given and enough of them fit, e.g. 90 deg). */
  function ticks(axis, pixels, spacing, base) {
    var out = [];
    var count = Math.max(3, pixels / spacing);
    if (axis.log) {
      var lo = Math.log(axis.lo) / Math.LN10;
      var hi = Math.log(axis.hi) / Math.LN10;
      if (hi - lo >= 1) {
        var every = Math.max(1, Math.ceil((hi - lo) / count));
        for (var e = Math.ceil(lo - 1e-9); e <= hi + 1e-9 && out.length < 100; e++) {
          if (e % every === 0) out.push({ v: Math.pow(10, e), label: fmt(Math.pow(10, e)) });
        }
        return out;
      }
    }
    var span = axis.hi - axis.lo;
    var step = niceStep(span, count);
    if (base && span / base >= 1.5) {
      var k = base;
      while (span / k > 1.5 * count) k *= 2;
      step = k;
    }
    for (var i = Math.ceil(axis.lo / step - 1e-9); i * step <= axis.hi + step * 1e-9; i++) {
      if (out.length >= 100) break;
      out.push({ v: i * step, label: tickLabel(i * step, step) });
    }
    return out;
  }

  /* --- a panel: one pair of axes and its series ------------------------------------ */

  function Panel(figure, spec, host, sharedX) {
    var self = this;
    var arrays = figure.spec.arrays;
    this.figure = figure;
    this.spec = spec;
    this.x = sharedX || new Axis(spec.xscale);
    this.y = new Axis(spec.yscale);
    this.series = spec.series.map(function (s) {
      var x = arrays[s.x];
      var span = s.span || [0, x.length];
      return {
        name: s.name,
        x: x,
        y: arrays[s.y],
        start: Math.max(0, span[0]),
        stop: Math.min(x.length, span[1]),
        groups: s.groups || [],
        color: s.color,
        dash: s.dash || [],
        width: s.width || 1.2,
        marker: s.marker,
        face: s.face || null,
        edge: s.edge || null,
        size: s.size || 4.5,
        line: s.line !== false,
        legend: s.legend !== false,
        extra: (s.extra || []).map(function (e) {
          return { name: e.name, unit: e.unit, values: arrays[e.values] };
        }),
      };
    });
    this.box = element("div", "rb-panel");
    if (spec.title) this.box.appendChild(element("div", "rb-panel-title", spec.title));
    this.canvas = element("canvas");
    this.readout = element("div", "rb-readout", "\u00a0");
    this.box.appendChild(this.canvas);
    this.box.appendChild(this.readout);
    host.appendChild(this.box);
    this.hover = null;
    this.drag = null;
    this.active = false; // clicked since the pointer came: the wheel zooms
    this.yManual = false;
    this.drawn = 0;

    var canvas = this.canvas;
    function local(e) {
      var r = canvas.getBoundingClientRect();
      return { x: e.clientX - r.left, y: e.clientY - r.top };
    }
    canvas.addEventListener(
      "wheel",
      function (e) {
        if (!self.active) {
          self.readout.className = "rb-readout rb-cursor";
          self.readout.textContent = "Click the plot to zoom it with the wheel.";
          return; // the page scrolls
        }
        e.preventDefault();
        var p = local(e);
        var unit = e.deltaMode === 1 ? 33 : e.deltaMode === 2 ? 400 : 1;
        self.zoom(Math.exp(e.deltaY * unit * 0.002), p.x, p.y, e.shiftKey);
      },
      { passive: false }
    );
    canvas.addEventListener("mousedown", function (e) {
      if (e.button !== 0) return;
      e.preventDefault();
      self.active = true;
      self.drag = { x: e.clientX, y: e.clientY };
    });
    window.addEventListener("mousemove", function (e) {
      if (!self.drag) return;
      var dx = e.clientX - self.drag.x;
      var dy = e.clientY - self.drag.y;
      self.drag = { x: e.clientX, y: e.clientY };
      self.pan(dx, dy);
    });
    window.addEventListener("mouseup", function () {
      self.drag = null;
    });
    canvas.addEventListener("mousemove", function (e) {
      if (self.drag) return;
      var p = local(e);
      self.point(p.x, p.y);
    });
    canvas.addEventListener("mouseleave", function () {
      self.active = false;
      self.hover = null;
      self.readout.textContent = "\u00a0";
      self.draw();
    });
    canvas.addEventListener("dblclick", function (e) {
      e.preventDefault();
      self.figure.reset();
    });
  }

  Panel.prototype.visible = function (s) {
    if (this.figure.isHidden(s.name)) return false;
    for (var g = 0; g < s.groups.length; g++) if (this.figure.isHidden(s.groups[g])) return false;
    return true;
  };

  /* The smallest and largest value of the visible points, along `axis` ("x" or "y"),
   * of the points whose x is inside the x range when `inside`. */
  Panel.prototype.extent = function (axis, inside) {
    var lo = Infinity;
    var hi = -Infinity;
    var target = this[axis];
    for (var i = 0; i < this.series.length; i++) {
      var s = this.series[i];
      if (!this.visible(s)) continue;
      for (var k = s.start; k < s.stop; k++) {
        var vx = s.x[k];
        var vy = s.y[k];
        if (!this.x.valid(vx) || !this.y.valid(vy)) continue;
        if (inside && (vx < this.x.lo || vx > this.x.hi)) continue;
        var v = axis === "x" ? vx : vy;
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
    if (!(lo <= hi)) return null;
    if (target.log) {
      lo = Math.max(lo, hi * 1e-8);
      var pad = Math.max(0.05 * (Math.log(hi / lo) / Math.LN10), 0.1);
      return [lo / Math.pow(10, pad), hi * Math.pow(10, pad)];
    }
    var margin = hi > lo ? 0.05 * (hi - lo) : Math.max(Math.abs(hi) * 0.05, 1e-300);
    return [lo - margin, hi + margin];
  };

  Panel.prototype.fit = function () {
    var range = this.extent("y", true);
    if (range) this.y.set(range[0], range[1]);
  };

  Panel.prototype.home = function () {
    var spec = this.spec;
    var x = spec.xlim || this.extent("x", false);
    if (x) this.x.set(x[0], x[1]);
    var y = spec.ylim || this.extent("y", true);
    if (y) this.y.set(y[0], y[1]);
    this.yManual = false;
    this.hover = null;
  };

  Panel.prototype.zoom = function (factor, px, py, vertical) {
    if (vertical || this.spec.zoom === "xy") {
      this.y.zoom(factor, py);
      this.yManual = true;
    }
    if (!vertical) this.x.zoom(factor, px);
    this.figure.changed(this, !vertical);
  };

  Panel.prototype.pan = function (dx, dy) {
    this.x.pan(dx);
    if (this.spec.zoom === "xy" || this.yManual) {
      this.y.pan(dy);
      this.yManual = true;
    }
    this.figure.changed(this, true);
  };

  /* Client coordinates of a data point (for tests and tools). */
  Panel.prototype.toClient = function (x, y) {
    var r = this.canvas.getBoundingClientRect();
    return { x: r.left + this.x.px(x), y: r.top + this.y.px(y) };
  };

  /* The readout at the pixel (px, py): the nearest drawn point within HOVER_PX, else
   * the cursor's coordinates. */
  Panel.prototype.point = function (px, py) {
    var best = null;
    var least = HOVER_PX * HOVER_PX;
    for (var i = 0; i < this.series.length; i++) {
      var s = this.series[i];
      if (!this.visible(s)) continue;
      for (var k = s.start; k < s.stop; k++) {
        if (!this.x.valid(s.x[k]) || !this.y.valid(s.y[k])) continue;
        var dx = this.x.px(s.x[k]) - px;
        var dy = this.y.px(s.y[k]) - py;
        var d = dx * dx + dy * dy;
        if (d <= least) {
          least = d;
          best = { series: s, k: k };
        }
      }
    }
    var spec = this.spec;
    this.hover = best;
    if (best) {
      this.readout.className = "rb-readout";
      this.readout.textContent = this.describe(best.series, best.k);
    } else {
      this.readout.className = "rb-readout rb-cursor";
      this.readout.textContent =
        this.quantity(spec.xname, this.x.value(px), spec.xunit, spec.rpm) +
        ", " +
        this.quantity(spec.yname, this.y.value(py), spec.yunit, false);
    }
    this.draw();
  };

  Panel.prototype.quantity = function (name, value, unit, rpm) {
    var text = name + " = " + fmt(value);
    if (unit && unit !== "-") text += " " + unit;
    if (rpm && finite(value)) text += " (" + fmt(value / RPM) + " rpm)";
    return text;
  };

  Panel.prototype.describe = function (s, k) {
    var spec = this.spec;
    var parts = [
      this.quantity(spec.xname, s.x[k], spec.xunit, spec.rpm),
      this.quantity(spec.yname, s.y[k], spec.yunit, false),
    ];
    for (var i = 0; i < s.extra.length; i++) {
      var e = s.extra[i];
      var v = e.values[k];
      if (typeof v === "string") parts.push(e.name + ": " + v);
      else parts.push(this.quantity(e.name, v, e.unit, false));
    }
    return s.name + ": " + parts.join(", ");
  };

  function marker(ctx, kind, x, y, size) {
    ctx.beginPath();
    if (kind === "v") {
      ctx.moveTo(x - size, y - size);
      ctx.lineTo(x + size, y - size);
      ctx.lineTo(x, y + size * 0.7);
    } else if (kind === "s") {
      ctx.rect(x - size * 0.8, y - size * 0.8, size * 1.6, size * 1.6);
    } else if (kind === "D") {
      ctx.moveTo(x, y - size);
      ctx.lineTo(x + size, y);
      ctx.lineTo(x, y + size);
      ctx.lineTo(x - size, y);
    } else {
      ctx.arc(x, y, size * 0.8, 0, 2 * Math.PI);
    }
    ctx.closePath();
  }

  /* The canvas (CSS px) and its margins; height 0 asks for a square plot area. */
  Panel.prototype.size = function () {
    var width = Math.max(160, this.canvas.clientWidth || this.box.clientWidth || 600);
    var left = width < NARROW ? NARROW_LEFT : MARGIN.left;
    var height = this.spec.height;
    if (!(height > 0)) height = width - left - MARGIN.right + MARGIN.top + MARGIN.bottom;
    return { width: width, height: height, left: left };
  };

  /* Equal scales on both axes (orbits): widen the range that is drawn more coarsely. */
  Panel.prototype.equalize = function () {
    var sx = (this.x.hi - this.x.lo) / Math.abs(this.x.b - this.x.a);
    var sy = (this.y.hi - this.y.lo) / Math.abs(this.y.b - this.y.a);
    var axis = sx < sy ? this.x : this.y;
    var scale = Math.max(sx, sy);
    var mid = 0.5 * (axis.lo + axis.hi);
    var half = 0.5 * scale * Math.abs(axis.b - axis.a);
    if (Math.abs(sx - sy) > 1e-9 * scale) axis.set(mid - half, mid + half);
  };

  Panel.prototype.draw = function () {
    var spec = this.spec;
    var size = this.size();
    var width = size.width;
    var height = size.height;
    var ratio = window.devicePixelRatio || 1;
    var canvas = this.canvas;
    canvas.style.height = height + "px";
    if (canvas.width !== Math.round(width * ratio)) canvas.width = Math.round(width * ratio);
    if (canvas.height !== Math.round(height * ratio)) canvas.height = Math.round(height * ratio);
    var ctx = canvas.getContext("2d");
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, width, height);
    var left = size.left;
    var right = width - MARGIN.right;
    var top = MARGIN.top;
    var bottom = height - MARGIN.bottom;
    this.x.a = left;
    this.x.b = right;
    this.y.a = bottom;
    this.y.b = top;
    if (spec.equal) this.equalize();
    var x = this.x;
    var y = this.y;
    var i, k;

    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, right - left, bottom - top);
    ctx.clip();
    (spec.bands || []).forEach(function (band) {
      var a = Math.max(left, x.px(band.lo));
      var b = Math.min(right, x.px(band.hi));
      if (b > a) {
        ctx.fillStyle = "rgba(240, 192, 64, 0.18)";
        ctx.fillRect(a, top, b - a, bottom - top);
      }
    });
    (spec.ybands || []).forEach(function (band) {
      // null: the edge of the plot (the red band below a log decrement of 0)
      var a = band.hi === null ? top : Math.max(top, y.px(band.hi));
      var b = band.lo === null ? bottom : Math.min(bottom, y.px(band.lo));
      if (b > a) {
        ctx.fillStyle = band.color || "rgba(214, 39, 40, 0.08)";
        ctx.fillRect(left, a, right - left, b - a);
      }
    });
    var xt = ticks(x, right - left, 80);
    var yt = ticks(y, bottom - top, 40, spec.ystep);
    ctx.strokeStyle = "rgba(0, 0, 0, 0.1)";
    ctx.lineWidth = 1;
    ctx.setLineDash([]);
    ctx.beginPath();
    xt.forEach(function (t) {
      var p = Math.round(x.px(t.v)) + 0.5;
      ctx.moveTo(p, top);
      ctx.lineTo(p, bottom);
    });
    yt.forEach(function (t) {
      var p = Math.round(y.px(t.v)) + 0.5;
      ctx.moveTo(left, p);
      ctx.lineTo(right, p);
    });
    ctx.stroke();
    (spec.vlines || []).forEach(function (line) {
      var p = x.px(line.x);
      ctx.strokeStyle = line.color;
      ctx.setLineDash(line.dash || []);
      ctx.beginPath();
      ctx.moveTo(p, top);
      ctx.lineTo(p, bottom);
      ctx.stroke();
    });
    (spec.hlines || []).forEach(function (line) {
      var p = y.px(line.y);
      ctx.strokeStyle = line.color;
      ctx.setLineDash(line.dash || []);
      ctx.beginPath();
      ctx.moveTo(left, p);
      ctx.lineTo(right, p);
      ctx.stroke();
    });

    var drawn = 0;
    for (i = 0; i < this.series.length; i++) {
      var s = this.series[i];
      if (!this.visible(s)) continue;
      ctx.strokeStyle = s.color;
      ctx.fillStyle = s.color;
      ctx.lineWidth = s.width;
      ctx.setLineDash(s.dash);
      var pen = false;
      if (s.line) ctx.beginPath();
      for (k = s.start; k < s.stop; k++) {
        var vx = s.x[k];
        var vy = s.y[k];
        if (!x.valid(vx) || !y.valid(vy)) {
          pen = false;
          continue;
        }
        var px = x.px(vx);
        var py = y.px(vy);
        if (px >= left && px <= right && py >= top && py <= bottom) drawn++;
        if (!s.line) continue;
        if (pen) ctx.lineTo(px, py);
        else ctx.moveTo(px, py);
        pen = true;
      }
      if (s.line) ctx.stroke();
      if (s.marker) {
        ctx.setLineDash([]);
        ctx.lineWidth = s.edge ? 0.9 : 0.6;
        ctx.strokeStyle = s.edge || "#000000";
        for (k = s.start; k < s.stop; k++) {
          if (!x.valid(s.x[k]) || !y.valid(s.y[k])) continue;
          marker(ctx, s.marker, x.px(s.x[k]), y.px(s.y[k]), s.size);
          // Black circles and squares are open (the critical speeds), as in the PNG.
          var open = s.color === "#000000" && (s.marker === "o" || s.marker === "s");
          ctx.fillStyle = s.face || (open ? "#ffffff" : s.color);
          ctx.fill();
          ctx.stroke();
        }
      }
    }
    if (this.hover) {
      var h = this.hover;
      var hx = x.px(h.series.x[h.k]);
      var hy = y.px(h.series.y[h.k]);
      ctx.setLineDash([3, 3]);
      ctx.strokeStyle = "rgba(0, 0, 0, 0.45)";
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(hx, top);
      ctx.lineTo(hx, bottom);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.lineWidth = 2;
      ctx.strokeStyle = h.series.color;
      ctx.beginPath();
      ctx.arc(hx, hy, 5, 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.restore();

    ctx.setLineDash([]);
    ctx.strokeStyle = "#333333";
    ctx.lineWidth = 1;
    ctx.strokeRect(left + 0.5, top + 0.5, right - left - 1, bottom - top - 1);
    ctx.fillStyle = "#1b1f24";
    ctx.font = FONT;
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    xt.forEach(function (t) {
      ctx.fillText(t.label, x.px(t.v), bottom + 4);
    });
    ctx.fillText(spec.xlabel || "", 0.5 * (left + right), bottom + 20);
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    yt.forEach(function (t) {
      ctx.fillText(t.label, left - 5, y.px(t.v));
    });
    ctx.save();
    ctx.translate(12, 0.5 * (top + bottom));
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = "center";
    ctx.fillText(spec.ylabel || "", 0, 0);
    ctx.restore();

    this.drawn = drawn;
    canvas.setAttribute("data-points", String(drawn));
    canvas.setAttribute("data-x", fmt(x.lo, 15) + " " + fmt(x.hi, 15));
    canvas.setAttribute("data-y", fmt(y.lo, 15) + " " + fmt(y.hi, 15));
  };

  /* --- a figure: its panels (x linked or not) and legend ---------------------------- */

  function Figure(host, spec) {
    var self = this;
    this.spec = spec;
    this.host = host;
    this.hidden = {};
    this.panels = [];
    host.appendChild(
      element(
        "div",
        "rb-help",
        "Interactive: hover to read values; click a plot, then the wheel zooms it " +
          "(shift + wheel: vertical only); drag to pan, double-click to reset; click a " +
          "legend entry to hide or show it."
      )
    );
    this.legend = element("div", "rb-legend");
    host.appendChild(this.legend);
    this.grid = element("div", "rb-grid");
    host.appendChild(this.grid);
    this.layout();
    var shared = spec.linkx ? new Axis(spec.panels[0].xscale) : null;
    spec.panels.forEach(function (p) {
      self.panels.push(new Panel(self, p, self.grid, shared));
    });
    this.makeLegend();
    this.reset();
  }

  Figure.prototype.layout = function () {
    var width = this.host.clientWidth || 900;
    var columns = Math.max(1, Math.min(this.spec.columns || 1, Math.floor(width / 170)));
    this.grid.style.gridTemplateColumns = "repeat(" + columns + ", minmax(0, 1fr))";
  };

  /* A legend entry hides the series of its name and those named after it
   * ("disk 1" also hides "disk 1 resonance peak"). */
  Figure.prototype.isHidden = function (name) {
    for (var key in this.hidden) {
      if (this.hidden[key] && (name === key || name.indexOf(key + " ") === 0)) return true;
    }
    return false;
  };

  /* A legend entry's sample, drawn as its series is (the same canvas calls): the
   * line in its colour, width and dash pattern, the marker with its face and edge. */
  function swatch(s) {
    var canvas = element("canvas", "rb-swatch");
    var ratio = window.devicePixelRatio || 1;
    var width = 26;
    var height = 10;
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
    canvas.style.width = width + "px";
    canvas.style.height = height + "px";
    canvas.setAttribute("data-dash", s.line ? s.dash.join(" ") : "none");
    var ctx = canvas.getContext("2d");
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    if (s.line) {
      ctx.strokeStyle = s.color;
      ctx.lineWidth = Math.max(1, s.width);
      ctx.setLineDash(s.dash);
      ctx.beginPath();
      ctx.moveTo(1, height / 2);
      ctx.lineTo(width - 1, height / 2);
      ctx.stroke();
    }
    if (s.marker) {
      var open = s.color === "#000000" && (s.marker === "o" || s.marker === "s");
      ctx.setLineDash([]);
      ctx.lineWidth = s.edge ? 0.9 : 0.6;
      ctx.strokeStyle = s.edge || "#000000";
      ctx.fillStyle = s.face || (open ? "#ffffff" : s.color);
      marker(ctx, s.marker, width / 2, height / 2, Math.min(s.size, 4));
      ctx.fill();
      ctx.stroke();
    }
    return canvas;
  }

  Figure.prototype.makeLegend = function () {
    var self = this;
    var seen = {};
    this.panels.forEach(function (panel) {
      panel.series.forEach(function (s) {
        if (!s.legend || seen[s.name]) return;
        seen[s.name] = true;
        var item = element("span");
        item.setAttribute("data-series", s.name);
        item.appendChild(swatch(s));
        item.appendChild(document.createTextNode(s.name));
        item.addEventListener("click", function () {
          self.hidden[s.name] = !self.hidden[s.name];
          item.className = self.hidden[s.name] ? "rb-off" : "";
          self.draw();
        });
        self.legend.appendChild(item);
      });
    });
  };

  Figure.prototype.reset = function () {
    this.panels.forEach(function (p) {
      p.home();
    });
    this.draw();
  };

  /* After a panel's ranges changed: linked panels follow in x, fitted ones refit y. */
  Figure.prototype.changed = function (panel, moved) {
    var targets = this.spec.linkx ? this.panels : [panel];
    targets.forEach(function (p) {
      if (moved && p.spec.yfit && !p.yManual) p.fit();
      p.draw();
    });
  };

  Figure.prototype.draw = function () {
    this.layout();
    this.panels.forEach(function (p) {
      p.draw();
    });
  };

  function start() {
    var nodes = document.querySelectorAll("script.rb-plot-data");
    for (var i = 0; i < nodes.length; i++) {
      var key = nodes[i].getAttribute("data-key");
      var host = document.getElementById("plot-" + key);
      if (!host) continue;
      try {
        host.hidden = false;
        figures[key] = new Figure(host, JSON.parse(nodes[i].textContent));
        var figure = host.closest("figure");
        if (figure) figure.className += " rb-live";
      } catch (error) {
        // The static image stays; the error still reaches the console.
        host.hidden = true;
        delete figures[key];
        setTimeout(function (e) {
          return function () {
            throw e;
          };
        }(error), 0);
      }
    }
    var pending = false;
    window.addEventListener("resize", function () {
      if (pending) return;
      pending = true;
      window.requestAnimationFrame(function () {
        pending = false;
        for (var key in figures) figures[key].draw();
      });
    });
  }

  window.rotorbeamFigures = figures; // by key: for tests and tools (panels, axes, readouts)
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
