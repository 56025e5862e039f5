% Steps and their places: every act, unplug and plug, and where it happens (R3, R8).
%
% Reads:
%   seq(X,N,L,C), table(X,C,V,W), init_stored(X,P), target(G,U), replacement(G,R),
%   connects(U,K), init_plugged(X,K), unplug_verb(X,V), plug_verb(X,V), unfix/1, fix/1,
%   resume(X,B), final(X,S)
% Defines:
%   step(S)            S is a job: act(X,N) (the N-th action of part X), unplug(X,K), plug(X,K)
%   step_part(S,X)     step S works on part X
%   step_kind(S,K)     K is act, unplug or plug
%   step_verb(S,V)     the verb of step S
%   where(S,P)         step S happens at place P
%   touch(S,X)         step S touches part X at its place (R5)
%   off(X,S) / on(X,S) step S takes X off the structure / fixes it on
%   site(X,P)          the place of part X (a replacement: its target's)
%   wires(X,K)         part X is (or will be) plugged into K
%   prec(S1,S2)        S1 ends before S2 starts (R6 order within a part, R8)

% Define
step(act(X,N)) :- seq(X,N,_,_).
step_part(act(X,N),X) :- step(act(X,N)).
step_kind(act(X,N),act) :- step(act(X,N)).
step_verb(act(X,N),V) :- seq(X,N,_,C), table(X,C,V,_).

site(X,X) :- unit(X).
site(R,U) :- replacement(G,R), target(G,U).

at_site(detach;remove;attach;replace;adjust_in;adjust_out).
where(act(X,N),P) :- seq(X,N,_,C), at_site(C), site(X,P).
where(act(X,N),W) :- seq(X,N,_,stow), table(X,stow,_,W).
where(act(X,N),P) :- seq(X,N,_,unstow), stored(X,N-1,P).

% where a part is stored before its N-th action
stored(X,B-1,P) :- init_stored(X,P), resume(X,B).
stored(X,N,W) :- seq(X,N,_,stow), table(X,stow,_,W).
stored(X,N,P) :- seq(X,N,_,C), C != stow, stored(X,N-1,P).

touch(act(X,N),X) :- seq(X,N,_,C), at_site(C).
off(X,act(X,N)) :- seq(X,N,_,C), unfix(C).
on(X,act(X,N))  :- seq(X,N,_,C), fix(C).

% connections: unplugged before the part comes off, plugged after it is fixed on
wires(X,K) :- connects(X,K).
wires(R,K) :- replacement(G,R), target(G,U), connects(U,K).
step(unplug(X,K)) :- wires(X,K), init_plugged(X,K), off(X,_).
% a part that ends attached is plugged everywhere, but where it stayed plugged
stays_plugged(X,K) :- init_plugged(X,K), not off(X,_).
step(plug(X,K))   :- wires(X,K), final(X,attached), not stays_plugged(X,K).
step_part(unplug(X,K),X) :- step(unplug(X,K)).
step_part(plug(X,K),X)   :- step(plug(X,K)).
step_kind(unplug(X,K),unplug) :- step(unplug(X,K)).
step_kind(plug(X,K),plug)     :- step(plug(X,K)).
step_verb(unplug(X,K),V) :- step(unplug(X,K)), unplug_verb(X,V).
step_verb(plug(X,K),V)   :- step(plug(X,K)), plug_verb(X,V).
where(unplug(X,K),K) :- step(unplug(X,K)).
where(plug(X,K),K)   :- step(plug(X,K)).
touch(unplug(X,K),X) :- step(unplug(X,K)).
touch(plug(X,K),X)   :- step(plug(X,K)).

prec(act(X,N-1),act(X,N)) :- step(act(X,N)), step(act(X,N-1)).
prec(unplug(X,K),S) :- step(unplug(X,K)), off(X,S).
prec(S,plug(X,K))   :- step(plug(X,K)), on(X,S).

% Test
:- step(S), not where(S,_).
:- step(S), not step_verb(S,_).
