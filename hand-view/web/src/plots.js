// Time plots of chosen coordinates under the 3D view, on a 2-D canvas.

/** Distinct line colours, one per plotted coordinate. */
export const PLOT_COLOURS = Object.freeze(['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b']);

/**
 * Draws q_i(t) of each plotted coordinate of `motion` (names from `names`)
 * and a cursor at sample `sample`. Revolute coordinates are shown in degrees.
 */
export function drawPlots(canvas, motion, coordinates, sample) {
  const context = canvas.getContext('2d');
  const { width, height } = canvas;
  context.clearRect(0, 0, width, height);
  context.fillStyle = '#ffffff';
  context.fillRect(0, 0, width, height);
  const margin = { left: 56, right: 12, top: 22, bottom: 24 };
  const plotWidth = width - margin.left - margin.right;
  const plotHeight = height - margin.top - margin.bottom;
  const t0 = motion.time[0];
  const t1 = motion.time[motion.time.length - 1];
  const scale = (i) => (coordinates[i].revolute ? 180 / Math.PI : 1000);
  let lo = Infinity;
  let hi = -Infinity;
  for (const i of motion.plotted) {
    for (const q of motion.q) {
      lo = Math.min(lo, q[i] * scale(i));
      hi = Math.max(hi, q[i] * scale(i));
    }
  }
  if (!(hi > lo)) {
    lo -= 1;
    hi += 1;
  }
  const x = (t) => margin.left + (t1 > t0 ? ((t - t0) / (t1 - t0)) * plotWidth : 0);
  const y = (v) => margin.top + (1 - (v - lo) / (hi - lo)) * plotHeight;
  context.strokeStyle = '#888888';
  context.strokeRect(margin.left, margin.top, plotWidth, plotHeight);
  context.fillStyle = '#333333';
  context.font = '12px sans-serif';
  context.fillText(hi.toFixed(1), 4, margin.top + 10);
  context.fillText(lo.toFixed(1), 4, margin.top + plotHeight);
  context.fillText(`${t0.toFixed(2)} s`, margin.left, height - 6);
  context.fillText(`${t1.toFixed(2)} s`, margin.left + plotWidth - 40, height - 6);
  motion.plotted.forEach((i, n) => {
    context.strokeStyle = PLOT_COLOURS[n % PLOT_COLOURS.length];
    context.beginPath();
    motion.q.forEach((q, k) => {
      const px = x(motion.time[k]);
      const py = y(q[i] * scale(i));
      if (k === 0) {
        context.moveTo(px, py);
      } else {
        context.lineTo(px, py);
      }
    });
    context.stroke();
    context.fillStyle = context.strokeStyle;
    const unit = coordinates[i].revolute ? '°' : 'mm';
    context.fillText(`${coordinates[i].name} (${unit})`, margin.left + 8 + 150 * n, 15);
  });
  context.strokeStyle = '#000000';
  context.beginPath();
  context.moveTo(x(motion.time[sample]), margin.top);
  context.lineTo(x(motion.time[sample]), margin.top + plotHeight);
  context.stroke();
}
