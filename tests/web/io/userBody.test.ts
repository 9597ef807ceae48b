import { createHash } from 'node:crypto';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { describe, expect, it } from 'vitest';
import { chooseBody, describeUserBody, USER_BODY_FILE } from '../../../web/io/userBody';

const sha = (d: Uint8Array) => createHash('sha256').update(d).digest('hex');
const files = { 'body.glb': { bytes: 10, sha256: 'a'.repeat(64) } };

describe('userBody', () => {
  it('finds a converted SMPL body under public/models/user/ and describes it', () => {
    const pub = fs.mkdtempSync(path.join(os.tmpdir(), 'umcvae-pub-'));
    expect(describeUserBody(pub, fs, sha)).toBeNull();
    expect(chooseBody('body.glb', files, null)).toEqual({ file: 'body.glb', info: files['body.glb'], user: false });

    fs.mkdirSync(path.join(pub, 'models', 'user'), { recursive: true });
    const data = new Uint8Array([1, 2, 3, 4, 5]);
    fs.writeFileSync(path.join(pub, 'models', USER_BODY_FILE), data);
    const user = describeUserBody(`${pub}/`, fs, sha);
    expect(user).toEqual({ file: 'user/body.glb', bytes: 5, sha256: sha(data) });
    // the page then loads the user's file with its own size and hash, not the manifest's body
    expect(chooseBody('body.glb', files, user)).toEqual({ file: 'user/body.glb', info: { bytes: 5, sha256: sha(data) }, user: true });
  });

  it('refuses an empty file with a message that says what to do', () => {
    const pub = fs.mkdtempSync(path.join(os.tmpdir(), 'umcvae-pub-'));
    fs.mkdirSync(path.join(pub, 'models', 'user'), { recursive: true });
    fs.writeFileSync(path.join(pub, 'models', USER_BODY_FILE), new Uint8Array(0));
    expect(() => describeUserBody(pub, fs, sha)).toThrow(/user\/body\.glb: the user body file is empty; re-run python -m umcvae\.body\.from_smpl/);
  });

  it('the committed build config wires it in (no probe from the page)', () => {
    const config = fs.readFileSync(path.join(__dirname, '../../../vite.config.ts'), 'utf8');
    expect(config).toMatch(/__USER_BODY__: JSON\.stringify\(userBody\)/);
    const main = fs.readFileSync(path.join(__dirname, '../../../web/main.ts'), 'utf8');
    expect(main).toMatch(/chooseBody\(manifest\.body\.file, manifest\.files, [^;]*__USER_BODY__\)/);
  });
});
