// The drape's cloth simulation off the main thread: ClothController (ClothController.ts) starts
// this module Worker, sends it the drape and the user's grabs, and gets frames back. The worker
// steps a ClothSolver (clothSolver.ts) at a fixed rate, and after each tick that moved the cloth
// sends the mesh's positions, normals and tangents in one transferred buffer; there are two such
// buffers, each coming back to the worker once the controller has copied it into the geometry, so
// nothing is allocated per frame and a slow main thread only makes the worker skip frames, never
// queue them. A worker that falls behind (a step is due already) sends a frame at most every 50 ms,
// so that the steps, not the frames, keep time. Once the solver sleeps the worker sends one last
// frame (moving: false) and stops its timer until the next message.
import { ClothSolver } from './clothSolver.ts';
import { FRAME_STRIDE, writeFrame, type ClothReply, type ClothRequest } from './clothFrame.ts';

interface WorkerScope {
  onmessage: ((e: MessageEvent<ClothRequest>) => void) | null;
  postMessage(message: ClothReply, transfer?: Transferable[]): void;
}

startLoop(self as unknown as WorkerScope);

function startLoop(scope: WorkerScope): void {
  let solver: ClothSolver | null = null;
  let dt = 1 / 60;
  let free: ArrayBuffer[] = [];
  let floats = 0;
  let epoch = 0;
  let timer: ReturnType<typeof setTimeout> | null = null;
  let last = 0;
  let lag = 0;
  /** A frame is owed: the cloth moved (or went to sleep) since the last one sent. */
  let owed = false;
  let stepTimes: number[] = [];
  let stepMs = 0;
  let statsAt = 0;
  let postedAt = 0;

  const post = (): void => {
    if (!solver || !owed) return;
    const buffer = free.pop();
    if (!buffer) return; // both buffers are with the controller: send when one comes back
    const out = new Float32Array(buffer);
    writeFrame(solver, out);
    owed = false;
    postedAt = performance.now();
    scope.postMessage({ type: 'frame', buffer, epoch, moving: !solver.asleep, stepMs, time: solver.time }, [buffer]);
  };

  const tick = (): void => {
    timer = null;
    if (!solver) return;
    const now = performance.now();
    lag += (now - last) / 1000;
    last = now;
    // Never catch up more than a few steps: a stalled worker slows the cloth down instead.
    if (lag > 3 * dt) lag = 3 * dt;
    while (lag >= dt && !solver.asleep) {
      lag -= dt;
      const t0 = performance.now();
      if (solver.step(dt)) owed = true;
      stepTimes.push(performance.now() - t0);
    }
    if (now - statsAt > 1000 && stepTimes.length) {
      stepMs = stepTimes.reduce((a, b) => a + b, 0) / stepTimes.length;
      stepTimes = [];
      statsAt = now;
    }
    // Behind (another step is due already), the steps come first: a frame at most every 50 ms.
    if (lag < dt || solver.asleep || now - postedAt > 50) post();
    schedule();
  };

  const schedule = (): void => {
    if (timer !== null || !solver || solver.asleep) return;
    const wait = Math.max(0, (dt - lag) * 1000 - (performance.now() - last));
    timer = setTimeout(tick, wait);
  };

  const wake = (): void => {
    if (timer !== null || !solver) return;
    last = performance.now();
    lag = dt; // step at once
    timer = setTimeout(tick, 0);
  };

  scope.onmessage = (e) => {
    const msg = e.data;
    try {
      switch (msg.type) {
        case 'init': {
          solver = new ClothSolver(msg.options);
          dt = 1 / msg.hz;
          floats = FRAME_STRIDE * solver.count + 6;
          free = [new ArrayBuffer(4 * floats), new ArrayBuffer(4 * floats)];
          if (msg.asleep) solver.reset();
          else wake();
          break;
        }
        case 'buffer':
          if (msg.buffer.byteLength === 4 * floats) free.push(msg.buffer);
          post();
          break;
        case 'grab':
          solver?.grab(msg.vertex, msg.target);
          wake();
          break;
        case 'drag':
          solver?.moveGrab(msg.target);
          wake();
          break;
        case 'release':
          solver?.release();
          wake();
          break;
        case 'wind':
          solver?.setWind(msg.on);
          wake();
          break;
        case 'reset':
          epoch = msg.epoch;
          solver?.reset();
          owed = false; // the controller shows the rest shape itself
          if (solver && !solver.asleep) wake();
          break;
      }
    } catch (err) {
      scope.postMessage({ type: 'error', message: err instanceof Error ? err.message : String(err) });
    }
  };
}
