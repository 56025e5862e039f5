% Tools: each arm holds one tool, changed only at the rack, one arm per tool (R2).
% A release of K is job rel(K), an acquire job acq(K); both happen at the
% tool rack. A tool with copies (tool_copies) may be out with that many arms at
% once; plan steps name the tool, never a copy. A tool is out of the rack from its acquire's start to its
% release's end. Between a release and the next acquire the arm holds `none`,
% which no step and no release accepts, so the acquire follows at the rack.
%
% Reads:
%   init_holds(A,K), arm(A,I), can_take(A,K), dur(J,D), run(A,J,t), start(A,J,t), needs(S,A,K),
%   step(S), tool_copies(K,N)
% Defines:
%   holds(A,K,t)       arm A holds tool K (or none) at tick t
%   in_use(A,K,t)      tool K is with arm A (held or being acquired) at tick t
%   changes(A,t)       a tool change of arm A takes effect at tick t

% Define
holds(A,K,0) :- init_holds(A,K).
holds(A,none,0) :- arm(A,_), not init_holds(A,_).

#program step(t).

% Generate
{ start(A,rel(K),t) } :- holds(A,K,t), K != none.
{ start(A,acq(K),t) : can_take(A,K) } :- holds(A,none,t).

% Define
changes(A,t) :- start(A,rel(K),t-D), dur(rel(K),D).
changes(A,t) :- start(A,acq(K),t-D), dur(acq(K),D).
holds(A,none,t) :- start(A,rel(K),t-D), dur(rel(K),D).
holds(A,K,t) :- start(A,acq(K),t-D), dur(acq(K),D).
holds(A,K,t) :- holds(A,K,t-1), not changes(A,t).
in_use(A,K,t) :- holds(A,K,t), K != none.
in_use(A,K,t) :- run(A,acq(K),t).

% Test
% a step needs its tool in hand
:- start(A,S,t), step(S), needs(S,A,K), not holds(A,K,t).
% a tool is with one arm at a time, or with at most as many as it has copies
:- in_use(A,K,t), in_use(B,K,t), A < B, not tool_copies(K,_).
:- tool_copies(K,N), #count{ A : in_use(A,K,t) } > N.
