/**
 * Parity at two threads: the clip cases of parity.test.ts on a decoder whose runtime runs two
 * threads (what an isolated page gets on a 2-core machine), against the same torch goldens
 * within the same 1e-4: threads change the speed, not the motion.
 */
import { describe } from 'vitest';
import * as ort from 'onnxruntime-web';
import { clipParityTests, loadGoldens, present } from './parityGoldens';

describe.skipIf(!present)('parity with torch at two threads', async () => {
  clipParityTests(await loadGoldens(ort, 2), 2);
});
