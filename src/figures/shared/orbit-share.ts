/**
 * An OrbitControls camera shared with the other window (presenter and audience): position,
 * target and zoom go out on every user change and come back in through the controls, so a
 * turned or zoomed view on one screen is the same on the other.
 */
import type { OrthographicCamera, PerspectiveCamera } from 'three';
import type { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import type { FigureContext } from '../figure.ts';

export function shareOrbit(
  ctx: FigureContext,
  orbit: OrbitControls,
  camera: PerspectiveCamera | OrthographicCamera,
): void {
  let applying = false;
  let dragging = false;
  const shared = ctx.shareView('camera', {
    read: () => [...camera.position.toArray(), ...orbit.target.toArray(), camera.zoom],
    apply(values) {
      if (values.length !== 7 || !values.every(Number.isFinite)) return;
      const [px, py, pz, tx, ty, tz, zoom] = values as [number, number, number, number, number, number, number];
      applying = true;
      try {
        camera.position.set(px, py, pz);
        orbit.target.set(tx, ty, tz);
        camera.zoom = zoom;
        camera.updateProjectionMatrix();
        orbit.update();
        // A camera set from outside (the other window, a link) has come to rest, as a user's turn
        // does at its end: figures that re-tessellate for the view listen for this.
        orbit.dispatchEvent({ type: 'end' });
      } finally {
        applying = false;
      }
      ctx.requestRender();
    },
  });
  orbit.addEventListener('start', () => (dragging = true));
  orbit.addEventListener('end', () => (dragging = false));
  // Only the user's turns and zooms go out: a figure reframing itself does so in both windows anyway.
  orbit.addEventListener('change', () => {
    if (!applying && dragging) shared.changed();
  });
}
