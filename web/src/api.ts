// REST client of dockpilotd (api/openapi.yaml). Every failure becomes an ApiError carrying the
// daemon's words (error.schema.json: message + JSON pointer), so the HMI can show it next to the
// control that caused it.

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

export type Role = 'viewer' | 'operator';

export class Api {
  constructor(public token: string) {}

  async request<T>(method: string, path: string, body?: unknown): Promise<T> {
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
      if (json && typeof json.message === 'string')
        throw new ApiError(res.status, json.error ?? 'error', json.message, json.pointer);
      throw new ApiError(res.status, 'error', text || res.statusText);
    }
    return json as T;
  }

  get<T>(path: string) {
    return this.request<T>('GET', path);
  }
  post<T>(path: string, body?: unknown) {
    return this.request<T>('POST', path, body ?? {});
  }
  put<T>(path: string, body: unknown) {
    return this.request<T>('PUT', path, body);
  }
  del<T>(path: string) {
    return this.request<T>('DELETE', path);
  }

  whoami() {
    return this.get<{ name: string; role: Role }>('/api/v1/whoami');
  }
}
