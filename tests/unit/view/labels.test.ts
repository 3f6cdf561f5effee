import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { leaderFor, placeLabels, type LabelBox, type LabelRequest } from '../../../src/view/labels.ts';

const view: LabelBox = { x: 0, y: 0, width: 400, height: 300 };

function placedBoxes(requests: readonly LabelRequest[], placements: ReturnType<typeof placeLabels>): LabelBox[] {
  return placements.flatMap((p, i) =>
    p.offset ? [{ ...requests[i]!.box, x: requests[i]!.box.x + p.offset.dx, y: requests[i]!.box.y + p.offset.dy }] : [],
  );
}

function overlap(a: LabelBox, b: LabelBox): boolean {
  return (
    a.x < b.x + b.width - 0.5 && b.x < a.x + a.width - 0.5 && a.y < b.y + b.height - 0.5 && b.y < a.y + a.height - 0.5
  );
}

describe('label layout pass', () => {
  it('leaves labels that do not touch where they are', () => {
    const requests = [
      { box: { x: 10, y: 10, width: 40, height: 18 }, priority: 0 },
      { box: { x: 100, y: 10, width: 40, height: 18 }, priority: 0 },
    ];
    expect(placeLabels(requests, view).map((p) => p.offset)).toEqual([
      { dx: 0, dy: 0 },
      { dx: 0, dy: 0 },
    ]);
  });

  it('moves the second of three stacked labels off the first, highest priority staying put', () => {
    const box = { x: 150, y: 150, width: 60, height: 18 };
    const requests = [
      { box, priority: 0 },
      { box, priority: 0 },
      { box, priority: 1 },
    ];
    const placements = placeLabels(requests, view);
    expect(placements[2]!.offset).toEqual({ dx: 0, dy: 0 });
    const boxes = placedBoxes(requests, placements);
    expect(boxes).toHaveLength(3);
    for (let i = 0; i < boxes.length; i++)
      for (let j = i + 1; j < boxes.length; j++) expect(overlap(boxes[i]!, boxes[j]!)).toBe(false);
  });

  it('pulls a label that sticks out of the view inside it, and avoids obstacles', () => {
    const requests = [{ box: { x: -20, y: 5, width: 60, height: 18 }, priority: 0 }];
    const [placement] = placeLabels(requests, view, [{ x: 0, y: 0, width: 400, height: 24 }]);
    const moved = placedBoxes(requests, [placement!])[0]!;
    expect(moved.x).toBeGreaterThanOrEqual(0);
    expect(moved.y).toBeGreaterThanOrEqual(24);
  });

  it('never returns two overlapping labels, nor one outside the view (dropping what does not fit)', () => {
    const arbBox = fc.record({
      x: fc.integer({ min: -40, max: 380 }),
      y: fc.integer({ min: -20, max: 290 }),
      width: fc.integer({ min: 10, max: 120 }),
      height: fc.integer({ min: 12, max: 30 }),
    });
    fc.assert(
      fc.property(
        fc.array(fc.record({ box: arbBox, priority: fc.integer({ min: 0, max: 2 }) }), { maxLength: 30 }),
        (requests) => {
          const boxes = placedBoxes(requests, placeLabels(requests, view));
          for (const b of boxes) {
            expect(b.x).toBeGreaterThanOrEqual(-0.5);
            expect(b.y).toBeGreaterThanOrEqual(-0.5);
            expect(b.x + b.width).toBeLessThanOrEqual(400.5);
            expect(b.y + b.height).toBeLessThanOrEqual(300.5);
          }
          for (let i = 0; i < boxes.length; i++)
            for (let j = i + 1; j < boxes.length; j++) expect(overlap(boxes[i]!, boxes[j]!)).toBe(false);
        },
      ),
      { seed: 11, numRuns: 200 },
    );
  });
});

describe('leader lines', () => {
  const box: LabelBox = { x: 100, y: 100, width: 60, height: 18 };

  it('draws none for a label moved to a neighbouring spot (a gap of at most one label height)', () => {
    // One spot up or down (height + 2 px): the anchor is half a height plus 2 px from the label.
    expect(leaderFor(box, { dx: 0, dy: -20 })).toBeNull();
    expect(leaderFor(box, { dx: 0, dy: 20 })).toBeNull();
    // Half a width sideways puts the anchor inside the moved box: no gap at all.
    expect(leaderFor(box, { dx: 32, dy: 0 })).toBeNull();
    // Exactly one label height of gap is still "beside".
    expect(leaderFor(box, { dx: 0, dy: -27 })).toBeNull();
  });

  it('draws one from the anchor to the nearest point of a label moved farther than one label height', () => {
    const line = leaderFor(box, { dx: 0, dy: -40 })!;
    expect(line).not.toBeNull();
    expect([line.fromX, line.fromY]).toEqual([130, 109]);
    // The moved box spans y 60..78, so its nearest point to the anchor is (130, 78).
    expect([line.toX, line.toY]).toEqual([130, 78]);
    expect(line.length).toBeCloseTo(31);
    const sideways = leaderFor(box, { dx: 130, dy: 0 })!;
    expect(sideways.toX).toBe(230);
    expect(sideways.length).toBeCloseTo(100);
  });

  it('never draws one for a label the layout pass left in place or moved one step', () => {
    const requests = [
      { box, priority: 1 },
      { box, priority: 0 },
    ];
    const [kept, moved] = placeLabels(requests, view);
    expect(kept!.offset).toEqual({ dx: 0, dy: 0 });
    expect(leaderFor(box, kept!.offset!)).toBeNull();
    expect(leaderFor(box, moved!.offset!)).toBeNull();
  });
});
