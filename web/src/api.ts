// REST client of dockpilotd (api/openapi.yaml). Every failure becomes an ApiError carrying the
// daemon's words (error.schema.json: message + JSON pointer), so the HMI can show it next to the
// control that caused it.

import type { components, paths } from './generated/openapi';

export class ApiError extends Error {
  constructor(
    public status: number,
    public code: string,
    message: string,
    public pointer?: string,
  ) {
    super(message);
  }
  /** One readable line: "422 invalid: /slots/0/width: must be > 0". */
  describe(): string {
    const where = this.pointer ? `${this.pointer}: ` : '';
    const status = this.status ? `${this.status} ` : '';
    return `${status}${this.code}: ${where}${this.message}`;
  }
}

// The daemon's operations, typed by the types generated from api/openapi.yaml
// (src/generated/openapi.ts, `npm run api:types`): a path, its parameters, the request body and
// the answer of every call below come from the API description, so renaming a field or a path
// there breaks `npm run build` (tsc) until the page follows.
export type Schemas = components['schemas'];

type Method = 'get' | 'put' | 'post' | 'delete';
/** The paths of the description that serve method M. */
export type PathsWith<M extends Method> = {
  [P in keyof paths]: [NonNullable<paths[P][M]>] extends [never] ? never : P;
}[keyof paths];
type Op<P extends keyof paths, M extends Method> = NonNullable<paths[P][M]>;
type JsonOf<R> = R extends { content: { 'application/json': infer B } } ? B : undefined;
type SuccessCode = 200 | 201 | 202 | 204;
/** The JSON body of the operation's 2xx answers (undefined for one without a body). */
export type Answer<O> = O extends { responses: infer R }
  ? { [C in keyof R & SuccessCode]: JsonOf<R[C]> }[keyof R & SuccessCode]
  : never;
type PathParams<O> = O extends { parameters: { path: infer X } } ? X : never;
type QueryParams<O> = O extends { parameters: { query?: infer X } } ? NonNullable<X> : never;
type Body<O> = O extends { requestBody: { content: { 'application/json': infer B } } } ? B : never;
/** Path parameters (required when the path has any), query parameters and the request body. */
export type Options<O> = ([PathParams<O>] extends [never] ? { path?: never } : { path: PathParams<O> }) &
  ([QueryParams<O>] extends [never] ? { query?: never } : { query?: QueryParams<O> }) &
  ([Body<O>] extends [never] ? { body?: never } : { body: Body<O> });
/** The calling token's role (GET /api/v1/whoami). */
export type Role = Answer<Op<'/api/v1/whoami', 'get'>>['role'];
type Args<O> = {} extends Options<O> ? [opts?: Options<O>] : [opts: Options<O>];

/** `/api/v1/plans/{id}` with {id: 'p1'} and ?tree=true -> `/api/v1/plans/p1?tree=true`. */
export function buildUrl(template: string, path?: Record<string, string>, query?: Record<string, unknown>): string {
  const url = template.replace(/\{(\w+)\}/g, (_, name: string) => {
    const v = path?.[name];
    if (v === undefined) throw new Error(`path parameter ${name} of ${template} is missing`);
    return encodeURIComponent(v);
  });
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(query ?? {})) if (v !== undefined) q.set(k, String(v));
  const qs = q.toString();
  return qs ? `${url}?${qs}` : url;
}

export class Api {
  constructor(public token: string) {}

  private async request<T>(method: string, path: string, body?: unknown): Promise<T> {
    const headers: Record<string, string> = { Authorization: `Bearer ${this.token}` };
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    let res: Response;
    try {
      res = await fetch(path, {
        method,
        headers,
        body: body === undefined ? undefined : JSON.stringify(body),
      });
    } catch (e) {
      throw new ApiError(0, 'network', `the daemon is not reachable (${(e as Error).message})`);
    }
    const text = await res.text();
    let json: any = null;
    if (text) {
      try {
        json = JSON.parse(text);
      } catch {
        json = null;
      }
    }
    if (!res.ok) {
      if (json && typeof json.message === 'string') {
        const err = json as Schemas['Error'];
        throw new ApiError(res.status, err.error ?? 'error', err.message, err.pointer);
      }
      throw new ApiError(res.status, 'error', text || res.statusText);
    }
    return json as T;
  }

  private call<M extends Method, P extends PathsWith<M>>(method: M, path: P, opts?: Options<Op<P, M>>) {
    const o = (opts ?? {}) as { path?: Record<string, string>; query?: Record<string, unknown>; body?: unknown };
    const url = buildUrl(path, o.path, o.query);
    // A POST without a body of its own sends {} (as the HMI always has).
    const body = method === 'post' ? (o.body ?? {}) : o.body;
    return this.request<Answer<Op<P, M>>>(method.toUpperCase(), url, body);
  }

  get<P extends PathsWith<'get'>>(path: P, ...[opts]: Args<Op<P, 'get'>>) {
    return this.call('get', path, opts);
  }
  post<P extends PathsWith<'post'>>(path: P, ...[opts]: Args<Op<P, 'post'>>) {
    return this.call('post', path, opts);
  }
  put<P extends PathsWith<'put'>>(path: P, ...[opts]: Args<Op<P, 'put'>>) {
    return this.call('put', path, opts);
  }
  del<P extends PathsWith<'delete'>>(path: P, ...[opts]: Args<Op<P, 'delete'>>) {
    return this.call('delete', path, opts);
  }

  whoami() {
    return this.get('/api/v1/whoami');
  }
}
