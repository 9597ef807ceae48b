/** Compile-time constants from vite.config.ts (`define`). */
declare const __USER_BODY__: import('./io/userBody.ts').UserBody | null;
