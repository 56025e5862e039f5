% Resources: durations, which arms may do a step, and which tool it needs (R2, R9).
%
% Reads:
%   step(S), step_part(S,X), step_kind(S,K), step_verb(S,V), where(S,P), may_act(X,A,R),
%   part_tool(X,K), part_bare(X), action_tool(X,C,K), action_bare(X,C), seq(X,N,L,C),
%   arm(A,I), bare_tool(A,K), tool(K), tool_rack(P),
%   kind_duration(K,D), verb_duration(V,D), own_ticks(S) (durations.lp: the part's own wins)
% Defines:
%   job(J)             J is a step or a tool change: rel(K) (put K back), acq(K) (take K)
%   dur(J,D)           job J lasts D ticks
%   move_ticks(D)      a move lasts D ticks
%   place_of(J,P)      job J happens at place P
%   own_tool(S)        act S needs its abstract action's own tool, not its part's (R2)
%   needs(S,A,K)       arm A needs tool K for step S
%   can_take(A,K)      arm A may hold tool K
%   allowed(A,S)       arm A may do step S
%   rank(A,S,R)        arm A is the R-th choice for step S

% Switch: only each part's first-choice arm acts (docs/reference.md, Rules R1-R10)
% - value '0': any permitted arm
% - value '1': only the first arm of the part's arms list
#const first_choice = 0.

% Define
ticks(K,D) :- kind_duration(K,D).
ticks(K,1) :- K = (move;release;acquire;act;unplug;plug), not kind_duration(K,_).
move_ticks(D) :- ticks(move,D).

has_verb_ticks(S) :- step_verb(S,V), verb_duration(V,_).
dur(S,D) :- step_verb(S,V), verb_duration(V,D), not own_ticks(S).
dur(S,D) :- step(S), not has_verb_ticks(S), not own_ticks(S), step_kind(S,K), ticks(K,D).

can_take(A,K) :- arm(A,_), tool(K).
can_take(A,K) :- bare_tool(A,K).
job(rel(K);acq(K)) :- can_take(_,K).
dur(rel(K),D) :- job(rel(K)), ticks(release,D).
dur(acq(K),D) :- job(acq(K)), ticks(acquire,D).
job(S) :- step(S).

place_of(S,P) :- where(S,P).
place_of(rel(K),P) :- job(rel(K)), tool_rack(P).
place_of(acq(K),P) :- job(acq(K)), tool_rack(P).

% an act whose abstract action names its own tool needs that one, not the part's
own_tool(act(X,N)) :- seq(X,N,_,C), action_tool(X,C,_).
own_tool(act(X,N)) :- seq(X,N,_,C), action_bare(X,C).
needs(act(X,N),A,K) :- step(act(X,N)), seq(X,N,_,C), action_tool(X,C,K), arm(A,_).
needs(act(X,N),A,K) :- step(act(X,N)), seq(X,N,_,C), action_bare(X,C), bare_tool(A,K).
needs(S,A,K) :- step_part(S,X), part_tool(X,K), arm(A,_), not own_tool(S).
needs(S,A,K) :- step_part(S,X), part_bare(X), bare_tool(A,K), not own_tool(S).

rank(A,S,R) :- step_part(S,X), may_act(X,A,R), needs(S,A,K), can_take(A,K).
allowed(A,S) :- rank(A,S,1).
allowed(A,S) :- rank(A,S,_), first_choice = 0.

% Test
:- step(S), not allowed(_,S).
